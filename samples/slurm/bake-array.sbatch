#!/bin/bash
# agmap on a Slurm cluster: one array task per shard of a batch manifest. Each task runs
# `agmap batch --shard auto`, which reads SLURM_ARRAY_TASK_ID/_COUNT/_MIN, so the array size is
# the shard count: change --array and nothing else. Jobs are assigned to shards by a hash of
# their output path, so adding jobs to the end of the manifest moves none of the others.
#
#   sbatch --array=0-15 samples/slurm/bake-array.sbatch /shared/assets/jobs.json /shared/agmap-cache
#   # then, when every task is done (exit code 0 only if every job of the manifest succeeded):
#   agmap batch-report /shared/assets/reports/all.json /shared/assets/reports/shard-*.json
#
# Arguments: the manifest, and a cache folder on a file system every node sees (optional; also
# AGMAP_CACHE). AGMAP is the agmap binary (default: agmap on PATH); AGMAP_REPORTS the folder of
# the per-shard reports (default: reports/ beside the manifest). The manifest's relative paths
# are relative to its own folder, so the nodes need the same mounts, not the same working folder.
#SBATCH --job-name=agmap-bake
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --output=agmap-bake-%A_%a.log
set -euo pipefail

manifest=${1:?usage: sbatch --array=0-(N-1) bake-array.sbatch JOBS.json [CACHE_DIR]}
cache=${2:-${AGMAP_CACHE:-}}
agmap=${AGMAP:-agmap}
reports=${AGMAP_REPORTS:-$(dirname "$manifest")/reports}
mkdir -p "$reports"

args=(batch "$manifest" --shard auto --jobs "${SLURM_CPUS_PER_TASK:-1}"
      --report "$reports/shard-${SLURM_ARRAY_TASK_ID}.json")
[ -n "$cache" ] && args+=(--cache "$cache")
# agmap's exit code (1 when a job failed) becomes the task's state: sacct shows FAILED tasks.
exec "$agmap" "${args[@]}"
