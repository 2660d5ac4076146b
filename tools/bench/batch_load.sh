#!/usr/bin/env bash
# Peak memory of `agmap batch` against the number of jobs (issue 20): manifests of N small jobs
# (one 36-vertex grid, euclidean, 2 isocontours, --jobs 2), each run REPEAT times under
# /usr/bin/time; prints N, the median wall seconds, the median peak RSS and its ratio to the
# smallest N of the same run.   tools/bench/batch_load.sh BUILD/agmap [REPEAT] [N...]
set -euo pipefail
agmap="$(realpath "$1")"
repeat="${2:-3}"
shift $(( $# > 1 ? 2 : 1 ))
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10 100 1000)
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
python3 - "$dir" <<'PY'
import sys
d = sys.argv[1]
with open(f"{d}/grid.obj", "w") as f:
    for y in range(6):
        for x in range(6):
            f.write(f"v {x} {y} {(x * y) % 3 * 0.1}\n")
    for y in range(5):
        for x in range(5):
            a = 6 * y + x + 1
            f.write(f"f {a} {a + 1} {a + 7}\nf {a} {a + 7} {a + 6}\n")
PY
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
base=""
printf "%6s %10s %14s %8s\n" jobs seconds "peak RSS MB" ratio
for n in "${sizes[@]}"; do
  python3 -c "
import json, sys
n = int(sys.argv[1])
json.dump({'defaults': {'metric': 'euclidean', 'isocontours': 2},
           'jobs': [{'input': 'grid.obj', 'output': f'out{n}/g{i}.glb', 'source-vertex': [i % 36]} for i in range(n)]},
          open(sys.argv[2], 'w'))" "$n" "$dir/jobs$n.json"
  : >"$dir/times$n"
  for _ in $(seq "$repeat"); do
    rm -rf "$dir/out$n" && mkdir -p "$dir/out$n"
    /usr/bin/time -f "%e %M" -o "$dir/t" "$agmap" batch "$dir/jobs$n.json" --jobs 2 --quiet --force
    cat "$dir/t" >>"$dir/times$n"
  done
  secs=$(cut -d' ' -f1 "$dir/times$n" | median)
  kb=$(cut -d' ' -f2 "$dir/times$n" | median)
  [ -n "$base" ] || base="$kb"
  printf "%6d %10.2f %14.1f %8.2f\n" "$n" "$secs" "$(echo "$kb / 1024" | bc -l)" "$(echo "$kb / $base" | bc -l)"
done
