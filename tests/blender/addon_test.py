"""The addon in a real Blender: install from a zip, enable, compute on a UV sphere and on a real
asset, compare with agmap's own --dump-values, check the curves object, and check that a bad
binary path is reported, not raised as a Python error."""

import math
import os
import subprocess
import sys

import bpy

agmap, addon_zip, data, work = sys.argv[sys.argv.index("--") + 1:]

failures = []
passes = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    (passes if condition else failures).append(what)


bpy.ops.preferences.addon_install(filepath=addon_zip)
bpy.ops.preferences.addon_enable(module="agmap")
prefs = bpy.context.preferences.addons["agmap"].preferences
prefs.binary_path = agmap


def reference_values(obj, sources, extra):
    """agmap's own --dump-values for the object's mesh, written here independently of the addon."""
    path = os.path.join(work, obj.name + "_ref.obj")
    with open(path, "w") as f:
        for v in obj.data.vertices:
            f.write("v %.9g %.9g %.9g\n" % tuple(v.co))
        for p in obj.data.polygons:
            f.write("f " + " ".join(str(i + 1) for i in p.vertices) + "\n")
    dump = os.path.join(work, obj.name + "_ref.txt")
    cmd = [agmap, "bake", path, "-o", os.path.join(work, obj.name + "_ref.glb"), "--dump-values", dump]
    for s in sources:
        cmd += ["--source-vertex", str(s)]
    subprocess.run(cmd + extra, check=True)
    with open(dump) as f:
        return [float(l) for l in f if l.strip()]


def same_values(obj, reference):
    attr = obj.data.attributes.get("ag_distance")
    if attr is None or attr.domain != "POINT" or attr.data_type != "FLOAT":
        return False
    got = [d.value for d in attr.data]
    if len(got) != len(obj.data.vertices) or len(got) != len(reference):
        return False
    for a, b in zip(got, reference):
        if math.isfinite(b):
            if abs(a - b) > 1e-5 * max(1.0, abs(b)):
                return False
        elif not math.isnan(a):
            return False
    return True


def select_only(obj, indices):
    """Leaves obj in Edit Mode with exactly `indices` selected, as an artist would."""
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="VERT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    for v in obj.data.vertices:
        v.select = v.index in indices
    bpy.ops.object.mode_set(mode="EDIT")


# 1. A UV sphere, sources from the Edit Mode selection, euclidean with isocontours.
bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=1.0)
sphere = bpy.context.active_object
sphere.name = "Sphere"
select_only(sphere, {0, 100})
bpy.ops.object.mode_set(mode="OBJECT")
check(sorted(v.index for v in sphere.data.vertices if v.select) == [0, 100], "exactly vertices 0 and 100 are selected")
bpy.ops.object.mode_set(mode="EDIT")
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", isocontours=6)
check(result == {"FINISHED"}, "compute on the sphere finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
check(same_values(sphere, reference_values(sphere, [0, 100], ["--metric", "euclidean"])),
      "ag_distance on every sphere vertex equals agmap --dump-values")
check(sphere.data.color_attributes.get("ag_distance_color") is not None, "a colour attribute to look at")
curves = bpy.data.objects.get("Sphere_AG_curves")
check(curves is not None and len(curves.data.edges) > 0, "Sphere_AG_curves exists with edges")
check(curves is not None and curves.parent == sphere, "the curves object is parented to the sphere")

# 1b. The texture option: agmap bakes on the sphere's active UV map (written into the OBJ) and the
# texture comes back as an image datablock.
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", texture=True, texture_size=128)
check(result == {"FINISHED"}, "compute with texture=True finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
image = bpy.data.images.get("Sphere_AG_distance")
check(image is not None, "the image datablock Sphere_AG_distance exists")
check(image is not None and tuple(image.size) == (128, 128), "the image is 128 x 128: %s" % (str(tuple(image.size)) if image else "none"))
check(image is not None and any(p > 0 for p in list(image.pixels)[3::4]), "the image has opaque (chart) texels")
status = bpy.context.window_manager.agmap_status
check("warning" not in status, "no warning when agmap bakes on the sphere's own UVs: %s" % status)

# 1c. UVs that overlap (both halves of the sphere folded onto one): agmap bakes on its own atlas,
# which Blender's UV map does not match, and the addon says so instead of handing back an image
# that silently fails to line up.
layer = sphere.data.uv_layers.active.data
for loop_uv in layer:
    u, v = loop_uv.uv
    loop_uv.uv = (1.0 - 2.0 * u if u > 0.5 else 2.0 * u, v)
bpy.ops.object.mode_set(mode="EDIT")
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", texture=True, texture_size=128)
check(result == {"FINISHED"}, "compute with overlapping UVs finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
status = bpy.context.window_manager.agmap_status
check("warning: the texture was baked on agmap's own UV atlas" in status and "overlaps" in status,
      "the status warns that the image is on agmap's atlas and why: %s" % status)
names = sorted(i.name for i in bpy.data.images if i.name.startswith("Sphere_AG_distance"))
check(names == ["Sphere_AG_distance"], "the rerun replaced the image instead of adding one: %s" % names)

# 2. A real asset from shared/data, the source nearest to the 3D cursor, the curvature speed.
bpy.ops.object.select_all(action="DESELECT")
bpy.ops.wm.obj_import(filepath=os.path.join(data, "meshes", "spot", "spot.obj"))
spot = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = spot
bpy.context.scene.cursor.location = spot.matrix_world @ spot.data.vertices[10].co
result = bpy.ops.agmap.compute(metric="curvature", sources="CURSOR", anisotropy=3.0)
check(result == {"FINISHED"}, "compute on spot finished: %s" % result)
check(same_values(spot, reference_values(spot, [10], ["--metric", "curvature", "--anisotropy", "3"])),
      "ag_distance on every spot vertex equals agmap --dump-values")

# 3. A bad binary path is reported (status and an operator report), not a Python traceback.
prefs.binary_path = os.path.join(work, "no-such-agmap")
try:
    result = bpy.ops.agmap.compute(metric="euclidean", sources="CURSOR")
except RuntimeError as e:  # Blender turns an operator's ERROR report into this for scripts
    result = {"CANCELLED"}
    check("agmap binary was not found" in str(e), "the error names the missing binary: %s" % e)
check(result == {"CANCELLED"}, "a bad binary path cancels the operator")
check(bpy.context.window_manager.agmap_status.startswith("failed"), "the failure is in the status")

print("blender: %d passed, %d failed" % (len(passes), len(failures)))
sys.exit(1 if failures else 0)
