"""The addon in a real Blender (Debian's 3.4, headless), one check per promise of issue 19:
installed from the zip scripts/build-blender-extension makes (the 4.2+ extension manifest checked
with tomllib against the fields Blender's extension docs require), option ranges and defaults
from `agmap manifest-schema`, the map equal to agmap's own --dump-values on a UV sphere and on
spot, a finite -1 and a boolean ag_reached on a part no source reaches (with the unreached share
reported and the source-per-part option offered), the atlas back as the UV map AG_atlas with the
image lining up with it, several objects in one `agmap batch` run, the exchange in binary files,
the Geometry Nodes isolines, and a missing binary reported with the places looked at."""

import math
import os
import re
import stat
import subprocess
import sys
import tomllib
import zipfile

import bpy
import numpy as np

agmap, addon_zip, data, work = sys.argv[sys.argv.index("--") + 1:]

failures = []
passes = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    (passes if condition else failures).append(what)


# --- 1. The zip: a legacy add-on and a 4.2+ extension ------------------------------------------
with zipfile.ZipFile(addon_zip) as z:
    names = z.namelist()
    manifest = tomllib.loads(z.read("agmap/blender_manifest.toml").decode("utf-8"))
    init_text = z.read("agmap/__init__.py").decode("utf-8")
check("agmap/__init__.py" in names and "agmap/blender_manifest.toml" in names,
      "the zip holds agmap/__init__.py and agmap/blender_manifest.toml beside it")
check(not any("__pycache__" in n or n.endswith(".pyc") for n in names), "the zip has no __pycache__")
# Required by Blender's extension manifest (schema 1.0.0): schema_version, id, version, name,
# tagline, maintainer, type, blender_version_min, license.
required = ("schema_version", "id", "version", "name", "tagline", "maintainer", "type", "blender_version_min", "license")
check(all(isinstance(manifest.get(k), (str, list)) and manifest.get(k) for k in required),
      "the manifest has every required field: missing %s" % [k for k in required if not manifest.get(k)])
check(manifest.get("schema_version") == "1.0.0", "schema_version 1.0.0")
check(manifest.get("id") == "agmap" and manifest["id"].isidentifier(), "id agmap (a Python identifier)")
check(manifest.get("type") == "add-on", "type add-on")
check(manifest.get("blender_version_min") == "4.2.0", "blender_version_min 4.2.0")
check(manifest.get("license") == ["SPDX:GPL-3.0-or-later"], "license [SPDX:GPL-3.0-or-later]: %s" % manifest.get("license"))
check(re.fullmatch(r"\d+\.\d+\.\d+", manifest.get("version", "")) is not None, "version is semantic: %s" % manifest.get("version"))
# Blender's validator (bl_pkg): tagline and each permission's reason are terse descriptions, at most
# 64 characters, ending in a letter, digit or closing bracket; permission keys from a fixed set.


def terse(text):
    return isinstance(text, str) and 0 < len(text) <= 64 and text == text.strip() and (text[-1].isalnum() or text[-1] in ")]}")


check(terse(manifest.get("tagline")), "tagline of at most 64 characters, no final punctuation")
permissions = manifest.get("permissions", {})
check(isinstance(permissions, dict) and set(permissions) <= {"files", "network", "clipboard", "camera", "microphone"}
      and all(terse(v) for v in permissions.values()), "permissions: a table of known keys with terse reasons")
check("__" not in manifest["id"] and not manifest["id"].startswith("_") and not manifest["id"].endswith("_"),
      "id with single separators, no leading or trailing _")
bl_version = re.search(r'"version":\s*\((\d+),\s*(\d+),\s*(\d+)\)', init_text)
check(bl_version is not None and ".".join(bl_version.groups()) == manifest.get("version"),
      "bl_info's version is the manifest's")

bpy.ops.preferences.addon_install(filepath=addon_zip)
bpy.ops.preferences.addon_enable(module="agmap")
import agmap as addon  # noqa: E402  (the installed package)
from agmap import exchange, runtime  # noqa: E402

prefs = bpy.context.preferences.addons["agmap"].preferences

# --- 2. A missing binary: the panel says where agmap was looked for ----------------------------
prefs.binary_path = ""
saved_path = os.environ.get("PATH", "")
os.environ["PATH"] = os.path.join(work, "empty-bin")
os.environ.pop("AGMAP_BINARY", None)
addon.reload_settings()
looked = runtime.state["looked"]
check(runtime.state["binary"] is None and os.path.join(work, "empty-bin", "agmap") in looked
      and "/usr/local/bin/agmap" in looked, "not found: the places looked at include PATH and install folders: %s" % looked)
check(runtime.state["problem"] is not None and "looked in" in runtime.state["problem"], "the problem says where it looked")


class Layout:
    """Records what a panel draws: labels and operator buttons (Panel.draw needs only a layout)."""

    def __init__(self, log):
        self.log = log

    def column(self, **kw):
        return self

    row = box = column

    def separator(self, **kw):
        pass

    def label(self, text="", **kw):
        self.log.append(("label", text))

    def prop(self, *a, **kw):
        self.log.append(("prop", a[1] if len(a) > 1 else ""))

    def prop_search(self, *a, **kw):
        pass

    def operator(self, idname, text="", **kw):
        self.log.append(("operator", idname, text))
        return type("Props", (), {"__annotations__": {}})()


def panel_draws():
    log = []
    panel = type("P", (), {"layout": Layout(log)})()
    bpy.types.AGMAP_PT_panel.draw(panel, bpy.context)
    return log


drawn = panel_draws()
labels = [e[1] for e in drawn if e[0] == "label"]
check(any("not found" in l for l in labels) and os.path.join(work, "empty-bin", "agmap") in labels
      and "/usr/local/bin/agmap" in labels and any("Preferences" in l for l in labels),
      "the panel lists where agmap was looked for and where to set it: %s" % labels)
try:
    result = bpy.ops.agmap.compute(sources="CURSOR")
except RuntimeError as e:
    result = {"CANCELLED"}
check(result == {"CANCELLED"}, "compute without a binary cancels")
os.environ["PATH"] = saved_path

# --- 3. Option ranges and defaults from agmap manifest-schema ----------------------------------
schema = exchange.option_specs(__import__("json").loads(subprocess.run([agmap, "manifest-schema"], check=True,
                                                                       stdout=subprocess.PIPE, text=True).stdout))
prefs.binary_path = agmap
props = bpy.ops.agmap.compute.get_rna_type().properties
check(runtime.state["binary"] == agmap, "the preference path is the binary used")
check(props["texture_size"].default == schema["texture-size"]["default"] and props["texture_size"].hard_max == schema["texture-size"]["max"],
      "texture size default and max are agmap's: %d, %d" % (props["texture_size"].default, props["texture_size"].hard_max))
check(props["anisotropy"].hard_max == schema["anisotropy"]["max"] and props["anisotropy"].hard_min == schema["anisotropy"]["min"],
      "anisotropy range is agmap's: %g..%g" % (props["anisotropy"].hard_min, props["anisotropy"].hard_max))
check(props["metric"].default == schema["metric"]["default"], "the speed default is agmap's: %s" % props["metric"].default)
# A binary with another table: the addon follows it (no copy of its own).
fake = os.path.join(work, "fake-agmap")
with open(fake, "w") as f:
    f.write("#!/usr/bin/env python3\nimport json, subprocess, sys\n"
            "if sys.argv[1:] == ['manifest-schema']:\n"
            "    s = json.loads(subprocess.run([%r, 'manifest-schema'], stdout=subprocess.PIPE).stdout)\n"
            "    p = s['properties']['defaults']['properties']\n"
            "    p['anisotropy']['maximum'] = 777\n    p['texture-size']['default'] = 512\n"
            "    print(json.dumps(s))\nelse:\n    sys.exit(subprocess.run([%r] + sys.argv[1:]).returncode)\n" % (agmap, agmap))
os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)
prefs.binary_path = fake
props = bpy.ops.agmap.compute.get_rna_type().properties
check(props["anisotropy"].hard_max == 777 and props["texture_size"].default == 512,
      "another binary's table changes the ranges: max %g, size %d" % (props["anisotropy"].hard_max, props["texture_size"].default))
prefs.binary_path = agmap


def reference_values(obj, sources, extra):
    """agmap's own --dump-values for the object's mesh (its loop triangles, as Blender draws it),
    written here as an OBJ independently of the addon."""
    path = os.path.join(work, obj.name + "_ref.obj")
    obj.data.calc_loop_triangles()
    with open(path, "w") as f:
        for v in obj.data.vertices:
            # %.17g: the float32 coordinates exactly, as the addon's .glb has them (with %.9g the
            # TI map moves by up to 1% of its range on the UV sphere: its neighbourhoods at radius
            # h are discrete, and 1e-9 moves h).
            f.write("v %.17g %.17g %.17g\n" % tuple(v.co))
        for t in obj.data.loop_triangles:
            f.write("f " + " ".join(str(i + 1) for i in t.vertices) + "\n")
    dump = os.path.join(work, obj.name + "_ref.txt")
    cmd = [agmap, "bake", path, "-o", os.path.join(work, obj.name + "_ref.glb"), "--dump-values", dump, "-q"]
    for s in sources:
        cmd += ["--source-vertex", str(s)]
    subprocess.run(cmd + extra, check=True)
    with open(dump) as f:
        return np.array([float(l) for l in f if l.strip()])


def attribute(obj, name, kind="FLOAT"):
    attr = obj.data.attributes.get(name)
    if attr is None or attr.domain != "POINT" or attr.data_type != kind:
        return None
    out = np.empty(len(attr.data), bool if kind == "BOOLEAN" else np.float32)
    attr.data.foreach_get("value", out)
    return out


def same_values(obj, reference):
    got = attribute(obj, "ag_distance")
    if got is None or len(got) != len(obj.data.vertices) or len(got) != len(reference):
        return False
    real = np.isfinite(reference) & (reference >= 0)
    ok_real = np.all(np.abs(got[real] - reference[real]) <= 1e-5 * np.maximum(1.0, np.abs(reference[real])))
    return bool(ok_real and np.all(got[~real] == -1.0))


def select_only(obj, indices):
    """Leaves obj in Edit Mode with exactly `indices` selected, as an artist would."""
    bpy.ops.object.mode_set(mode="OBJECT")
    for items in (obj.data.vertices, obj.data.edges, obj.data.polygons):
        items.foreach_set("select", np.zeros(len(items), bool))
    for v in obj.data.vertices:
        v.select = v.index in indices
    bpy.ops.object.mode_set(mode="EDIT")


def only_active(obj):
    if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    bpy.ops.object.select_all(action="DESELECT")
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


# --- 4. A UV sphere: the map, the curves, the binary exchange ----------------------------------
bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=1.0)
sphere = bpy.context.active_object
sphere.name = "Sphere"
select_only(sphere, {0, 100})
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", isocontours=6)
check(result == {"FINISHED"}, "compute on the sphere finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
check(same_values(sphere, reference_values(sphere, [0, 100], ["--metric", "euclidean"])),
      "ag_distance on every sphere vertex equals agmap --dump-values")
cmd = runtime.state["last_command"]
check(cmd[1] == "bake" and cmd[2].endswith(".glb") and cmd[cmd.index("-o") + 1].endswith(".glb")
      and "--dump-values" not in cmd, "one object: agmap bake, .glb in and out, no text values: %s" % cmd[1:5])
check(sphere.data.color_attributes.get("ag_distance_color") is not None, "a colour attribute to look at")
reached = attribute(sphere, "ag_reached", "BOOLEAN")
check(reached is not None and reached.all(), "ag_reached is a boolean point attribute, True everywhere on a reached sphere")
curves = bpy.data.objects.get("Sphere_AG_curves")
check(curves is not None and len(curves.data.edges) > 0, "Sphere_AG_curves exists with edges")
check(curves is not None and curves.parent == sphere, "the curves object is parented to the sphere")

# --- 5. The texture on the sphere's own UVs ----------------------------------------------------
bpy.ops.object.mode_set(mode="EDIT")
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", texture=True, texture_size=128)
check(result == {"FINISHED"}, "compute with texture=True finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
image = bpy.data.images.get("Sphere_AG_distance")
check(image is not None and tuple(image.size) == (128, 128), "the image is 128 x 128: %s" % (str(tuple(image.size)) if image else "none"))
check(image is not None and any(p > 0 for p in list(image.pixels)[3::4]), "the image has opaque (chart) texels")
status = bpy.context.window_manager.agmap_status
check("warning" not in status and sphere.data.uv_layers.get("AG_atlas") is None,
      "on the sphere's own UVs: no warning, no AG_atlas: %s" % status)


def lineup(obj, image, uv_name):
    """The share of loops whose texel under the UV map `uv_name` holds the loop vertex's value
    (the PNG is the map normalised over the reached range; 3% of the range allows a texel's
    gradient at 128 texels)."""
    mesh = obj.data
    d = attribute(obj, "ag_distance")
    reached = attribute(obj, "ag_reached", "BOOLEAN")
    lo, hi = d[reached].min(), d[reached].max()
    uv = np.empty(len(mesh.loops) * 2, np.float32)
    mesh.uv_layers[uv_name].data.foreach_get("uv", uv)
    uv = uv.reshape(-1, 2)
    loop_vertex = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    w, h = image.size
    px = np.empty(w * h * 4, np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(h, w, 4)
    x = np.clip((uv[:, 0] * w).astype(int), 0, w - 1)
    y = np.clip((uv[:, 1] * h).astype(int), 0, h - 1)
    tex = lo + px[y, x, 0] * (hi - lo)
    good = np.abs(tex - d[loop_vertex]) <= 0.03 * (hi - lo)
    return float(np.mean(good[reached[loop_vertex]]))


# --- 6. Overlapping UVs: agmap's atlas comes back as AG_atlas and the image lines up -----------
layer = sphere.data.uv_layers.active.data
for loop_uv in layer:
    u, v = loop_uv.uv
    loop_uv.uv = (1.0 - 2.0 * u if u > 0.5 else 2.0 * u, v)
bpy.ops.object.mode_set(mode="EDIT")
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", texture=True, texture_size=128)
check(result == {"FINISHED"}, "compute with overlapping UVs finished: %s" % result)
bpy.ops.object.mode_set(mode="OBJECT")
status = bpy.context.window_manager.agmap_status
check("AG_atlas" in status and "overlaps" in status, "the status says the image is on agmap's atlas, why, and AG_atlas: %s" % status)
check(sphere.data.uv_layers.get("AG_atlas") is not None, "the UV map AG_atlas exists")
image = bpy.data.images.get("Sphere_AG_distance")
names = sorted(i.name for i in bpy.data.images if i.name.startswith("Sphere_AG_distance"))
check(names == ["Sphere_AG_distance"], "the rerun replaced the image instead of adding one: %s" % names)
on_atlas = lineup(sphere, image, "AG_atlas")
on_folded = lineup(sphere, image, sphere.data.uv_layers[0].name)
# Measured: 1.0 of the loops on AG_atlas (quads cut by an atlas seam are reported, none here), 0.3
# on the folded map the image is not made for.
check(on_atlas >= 0.97, "the image lines up with AG_atlas: %.3f of loops on the right texel" % on_atlas)
check(on_folded < 0.8, "and not with the folded UVs (the check can fail): %.3f" % on_folded)
check(len(sphere.data.vertices) == 32 * 15 + 2 and len(sphere.data.polygons) == 32 * 16, "the sphere's topology is intact")

# --- 7. Two spheres in one object, the source on one: -1 and ag_reached, the share reported ----
bpy.ops.object.select_all(action="DESELECT")
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.0, location=(0, 0, 0))
twins = bpy.context.active_object
twins.name = "Twins"
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
bpy.ops.mesh.duplicate_move(TRANSFORM_OT_translate={"value": (3.0, 0.0, 0.0)})
bpy.ops.object.mode_set(mode="OBJECT")
n_twin = len(twins.data.vertices)
select_only(twins, {0})
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED")
bpy.ops.object.mode_set(mode="OBJECT")
check(result == {"FINISHED"}, "compute on two spheres finished: %s" % result)
d = attribute(twins, "ag_distance")
reached = attribute(twins, "ag_reached", "BOOLEAN")
far = np.array([v.co.x > 1.5 for v in twins.data.vertices])
check(d is not None and bool(np.all(np.isfinite(d))), "ag_distance is finite everywhere (no NaN)")
check(reached is not None and bool(np.all(reached == ~far)), "ag_reached is False exactly on the sphere without a source")
check(d is not None and bool(np.all(d[far] == -1.0)) and bool(np.all(d[~far] >= 0)), "-1 on the unreached sphere, >= 0 on the other")
status = bpy.context.window_manager.agmap_status
check("%d of %d vertices (50.0%%) unreached" % (n_twin // 2, n_twin) in status,
      "the status gives the unreached share: %s" % status)
check("unreached: 1 of its 2 parts has no source" in status, "and why, from agmap's report: %s" % status)
check(bpy.context.window_manager.agmap_partial, "the partial map is flagged for the panel")
if "source_per_part" in bpy.ops.agmap.compute.get_rna_type().properties:
    drawn = panel_draws()
    check(("operator", "agmap.compute", "Compute with a source on every part") in drawn,
          "the panel offers the source-per-part option: %s" % [e for e in drawn if e[0] == "operator"])
    check("--source-per-part" in bpy.context.window_manager.agmap_status, "and the report names it")
    select_only(twins, {0})
    result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED", source_per_part=True)
    bpy.ops.object.mode_set(mode="OBJECT")
    reached = attribute(twins, "ag_reached", "BOOLEAN")
    check(result == {"FINISHED"} and reached is not None and bool(reached.all()),
          "source_per_part: every part reached")
    check("unreached" not in bpy.context.window_manager.agmap_status, "and no partial-map warning")
else:
    check(False, "the binary has --source-per-part (agmap manifest-schema lists source-per-part)")

# --- 8. Several objects, one press, one agmap batch run, each with its own sources -------------
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.0, location=(0, 6, 0))
ball_a = bpy.context.active_object
ball_a.name = "BallA"
bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.7, location=(0, 9, 0))
ball_b = bpy.context.active_object
ball_b.name = "BallB"
for obj, picked in ((ball_a, {5}), (ball_b, {0, 50})):
    only_active(obj)
    for items in (obj.data.vertices, obj.data.edges, obj.data.polygons):
        items.foreach_set("select", np.zeros(len(items), bool))
    for v in obj.data.vertices:
        v.select = v.index in picked
only_active(ball_a)
ball_b.select_set(True)
bpy.ops.object.mode_set(mode="EDIT")  # both in multi-object Edit Mode, each with its own selection
result = bpy.ops.agmap.compute(metric="euclidean", sources="SELECTED")
bpy.ops.object.mode_set(mode="OBJECT")
check(result == {"FINISHED"}, "compute on two selected objects finished: %s" % result)
cmd = runtime.state["last_command"]
check(cmd[1] == "batch", "one agmap batch run: %s" % cmd[1:3])
check(same_values(ball_a, reference_values(ball_a, [5], ["--metric", "euclidean"])), "BallA's map from its own source")
check(same_values(ball_b, reference_values(ball_b, [0, 50], ["--metric", "euclidean"])), "BallB's map from its own sources")

# --- 9. Geometry Nodes: the isoline group, made on request ---------------------------------------
only_active(sphere)
check(bpy.data.node_groups.get("AG Isolines") is None, "no node group before it is asked for")
result = bpy.ops.agmap.add_isolines(spacing=0.5, thickness=0.01)
check(result == {"FINISHED"}, "add_isolines finished")
mod = sphere.modifiers.get("AG Isolines")
check(mod is not None and mod.type == "NODES" and mod.node_group is not None and mod.node_group.name == "AG Isolines",
      "the modifier AG Isolines uses the node group AG Isolines")


def isoline_tubes(obj):
    """The evaluated vertices of the AG isoline tubes (the faces with that material)."""
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
    names = [m.name if m else "" for m in ev.materials]
    co = np.empty(len(ev.vertices) * 3, np.float32)
    ev.vertices.foreach_get("co", co)
    mat = np.empty(len(ev.polygons), np.int32)
    ev.polygons.foreach_get("material_index", mat)
    picked = set()
    if "AG isoline" in names:
        k = names.index("AG isoline")
        for p in ev.polygons:
            if mat[p.index] == k:
                picked.update(p.vertices)
    out = co.reshape(-1, 3)[sorted(picked)] if picked else np.zeros((0, 3), np.float32)
    obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh_clear()
    return out


check(len(isoline_tubes(sphere)) > 0, "tubes on the sphere's AG map")
# Known answer: ag_distance = z + 1 on a UV sphere, spacing 0.25: the isolines are the circles
# z = -0.75 ... 0.75 (7 levels, the equator through vertices), each tube vertex within the radius
# (0.01; a hexagon profile: measured 0.00866) of its level, since z is linear along every edge.
bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=1.0, location=(0, -6, 0))
lined = bpy.context.active_object
lz = np.empty(len(lined.data.vertices) * 3, np.float32)
lined.data.vertices.foreach_get("co", lz)
lz = lz.reshape(-1, 3)[:, 2] + 1.0
lined.data.attributes.new("ag_distance", "FLOAT", "POINT").data.foreach_set("value", lz)
result = bpy.ops.agmap.add_isolines(spacing=0.25, thickness=0.01)
tz = isoline_tubes(lined)[:, 2] + 1.0
levels = np.round(tz / 0.25) * 0.25
check(result == {"FINISHED"} and len(tz) > 0 and float(np.abs(tz - levels).max()) <= 0.01,
      "every isoline tube vertex lies within its radius of a level: worst %.4f" % (float(np.abs(tz - levels).max()) if len(tz) else -1))
check(sorted(set(np.round(levels, 3).tolist())) == [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75],
      "the 7 levels are all drawn: %s" % sorted(set(np.round(levels, 3).tolist())))
lined.data.attributes["ag_distance"].data.foreach_set("value", np.where(lz > 1.0, -1.0, lz).astype(np.float32))
lined.data.update()
tz = isoline_tubes(lined)[:, 2] + 1.0
check(len(tz) > 0 and float(tz.max()) <= 1.0 + 0.01, "no isolines where ag_distance is -1 (unreached): top %.3f" % (float(tz.max()) if len(tz) else -1))

# --- 10. A real asset: spot, the source nearest to the 3D cursor, the curvature speed -----------
bpy.ops.object.select_all(action="DESELECT")
bpy.ops.wm.obj_import(filepath=os.path.join(data, "meshes", "spot", "spot.obj"))
spot = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = spot
bpy.context.scene.cursor.location = spot.matrix_world @ spot.data.vertices[10].co
result = bpy.ops.agmap.compute(metric="curvature", sources="CURSOR", strength="ANISOTROPY", anisotropy=3.0)
check(result == {"FINISHED"}, "compute on spot finished: %s" % result)
check(same_values(spot, reference_values(spot, [10], ["--metric", "curvature", "--anisotropy", "3"])),
      "ag_distance on every spot vertex equals agmap --dump-values")

# --- 11. A bad binary path: reported (status and an operator report), not a Python traceback ---
prefs.binary_path = os.path.join(work, "no-such-agmap")
try:
    result = bpy.ops.agmap.compute(sources="CURSOR")
except RuntimeError as e:  # Blender turns an operator's ERROR report into this for scripts
    result = {"CANCELLED"}
    check("agmap binary was not found" in str(e) and "no-such-agmap" in str(e), "the error names the missing binary: %s" % e)
check(result == {"CANCELLED"}, "a bad binary path cancels the operator")
check(bpy.context.window_manager.agmap_status.startswith("failed"), "the failure is in the status")

print("blender: %d passed, %d failed" % (len(passes), len(failures)))
sys.exit(1 if failures else 0)
