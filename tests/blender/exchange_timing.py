"""How long the addon's button takes against agmap's own bake of the same mesh (issue 19: within
1.2x on 100K+ vertices). Not a test (these machines are noisy): run by hand and record the medians
in docs/blender.md.
usage: blender -b --factory-startup -noaudio --python tests/blender/exchange_timing.py -- AGMAP ADDON_ZIP WORK [METRIC] [SUBDIVISIONS] [RUNS]"""

import os
import statistics
import subprocess
import sys
import time

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
agmap, addon_zip, work = args[:3]
metric = args[3] if len(args) > 3 else "euclidean"
subdivisions = int(args[4]) if len(args) > 4 else 7
runs = int(args[5]) if len(args) > 5 else 3

bpy.ops.preferences.addon_install(filepath=addon_zip)
bpy.ops.preferences.addon_enable(module="agmap")
bpy.context.preferences.addons["agmap"].preferences.binary_path = agmap

bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=subdivisions, radius=1.0)
obj = bpy.context.active_object
mesh = obj.data
for v in mesh.vertices:
    v.select = v.index == 0
mesh.calc_loop_triangles()
obj_path = os.path.join(work, "sphere.obj")
with open(obj_path, "w") as f:
    for v in mesh.vertices:
        f.write("v %.17g %.17g %.17g\n" % tuple(v.co))
    for t in mesh.loop_triangles:
        f.write("f %d %d %d\n" % tuple(i + 1 for i in t.vertices))

cli, button = [], []
for _ in range(runs):
    t = time.perf_counter()
    subprocess.run([agmap, "bake", obj_path, "-o", os.path.join(work, "cli.glb"), "--metric", metric,
                    "--source-vertex", "0", "-q"], check=True)
    cli.append(time.perf_counter() - t)
    t = time.perf_counter()
    assert bpy.ops.agmap.compute(metric=metric, sources="SELECTED") == {"FINISHED"}
    button.append(time.perf_counter() - t)
c, b = statistics.median(cli), statistics.median(button)
print("timing: %d vertices, %s, %d runs: agmap bake %.2f s, button %.2f s (median), ratio %.3f; all cli %s button %s"
      % (len(mesh.vertices), metric, runs, c, b, b / c, ["%.2f" % x for x in cli], ["%.2f" % x for x in button]))
