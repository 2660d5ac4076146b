"""bpy.ops.agmap.compute(): run agmap on the selected meshes (one `agmap bake` for one object, one
`agmap batch` for several) and bring the results back by vertex index. The exchange is binary both
ways: each mesh goes out as a .glb written from numpy arrays (foreach_get) and agmap's baked .glb
comes back into numpy (foreach_set): ag_distance, ag_reached and, when agmap made its own UV
atlas for the texture, the UV map AG_atlas. From the UI it runs in the background of Blender's
event loop (a modal operator polling the process on a timer); from scripts and in background mode
it runs to the end before returning."""

import os
import queue
import shutil
import subprocess
import tempfile
import threading

import bpy
import mathutils
import numpy as np

from . import exchange, properties, runtime

ATLAS_UV_NAME = "AG_atlas"


class JobError(Exception):
    pass


class Part:
    """One object of a press: its files and where its results go."""

    def __init__(self, folder, k, obj):
        self.object_name = obj.name
        stem = os.path.join(folder, "%d" % k)
        self.input = stem + "_in.glb"
        self.output = stem + "_out.glb"
        self.curves = stem + "_curves.json"
        self.report = stem + "_report.json"
        self.texture = None
        self.vertex_count = 0
        self.tri_loops = None        # 3*#T: the loop of each triangle corner we sent
        self.tri_polygons = None     # #T: the polygon of each triangle
        self.new_mesh = None         # an evaluated copy when modifiers change the vertex count
        self.options = {}


class Job:
    """One press: every part, the command line, and agmap's output lines."""

    def __init__(self):
        self.folder = tempfile.mkdtemp(prefix="agmap-blender-")
        self.parts = []
        self.manifest = os.path.join(self.folder, "jobs.json")
        self.batch_report = os.path.join(self.folder, "batch_report.json")
        self.command = []
        self.process = None
        self.lines = queue.Queue()
        self.messages = []           # everything agmap printed that is not progress
        self.progress = 0.0
        self.was_edit = False
        self.settings = {}

    def cleanup(self):
        shutil.rmtree(self.folder, ignore_errors=True)


def _settings_dict(op):
    return {name: getattr(op, name) for name in properties.setting_names(runtime.state["specs"])}


# foreach_get copies without a per-item Python call only when the array's type is the property's
# raw type: in Blender 3.4 loop and loop-triangle indices are unsigned (uint32: 0.05 s for 327K
# triangles instead of 0.36 s as int32); later versions store them as int. Values are the same.
LOOP_INDEX = np.uint32 if bpy.app.version < (3, 6, 0) else np.int32
TRI_INDEX = np.uint32 if bpy.app.version < (4, 1, 0) else np.int32


def _array(collection, attr, dtype, width=1):
    out = np.empty(len(collection) * width, dtype)
    collection.foreach_get(attr, out)
    return out


def _sources(context, obj, mesh, settings, co):
    if settings["sources"] == "SELECTED":
        picked = np.flatnonzero(_array(mesh.vertices, "select", bool))
        if len(picked) == 0:
            raise JobError("%s: no vertex is selected: select source vertices in Edit Mode" % obj.name)
        return picked.tolist()
    if settings["sources"] == "GROUP":
        group = obj.vertex_groups.get(settings["vertex_group"])
        if group is None:
            raise JobError("%s: the object has no vertex group '%s'" % (obj.name, settings["vertex_group"]))
        picked = [v.index for v in mesh.vertices for g in v.groups if g.group == group.index and g.weight > 0.5]
        if not picked:
            raise JobError("%s: the vertex group '%s' has no vertex with weight above 0.5" % (obj.name, group.name))
        return picked
    if len(co) == 0:
        raise JobError("%s: the mesh has no vertices" % obj.name)
    local = obj.matrix_world.inverted() @ context.scene.cursor.location
    return [int(np.argmin(((co - np.array(local, np.float32)) ** 2).sum(axis=1)))]


def _export(part, obj, mesh, settings, context):
    """Writes the part's .glb and sets its bake options."""
    co = _array(mesh.vertices, "co", np.float32, 3).reshape(-1, 3)
    sources = _sources(context, obj, obj.data if part.new_mesh is not None else mesh, settings,
                       _array(obj.data.vertices, "co", np.float32, 3).reshape(-1, 3) if part.new_mesh is not None else co)
    source_points = []
    if part.new_mesh is not None:
        # The modifiers changed the topology: the sources become points, the results a new object.
        source_points = [tuple(obj.data.vertices[i].co) for i in sources]
        sources = []
    mesh.calc_loop_triangles()
    if len(mesh.loop_triangles) == 0:
        raise JobError("the mesh '%s' has no faces" % obj.name)
    part.vertex_count = len(co)
    part.tri_loops = _array(mesh.loop_triangles, "loops", TRI_INDEX, 3).astype(np.int64)
    part.tri_polygons = _array(mesh.loop_triangles, "polygon_index", TRI_INDEX).astype(np.int64)
    tri_verts = _array(mesh.loop_triangles, "vertices", TRI_INDEX, 3)
    if settings["texture"]:
        part.texture = os.path.join(os.path.dirname(part.input), os.path.basename(part.input)[:-7] + "_distance.png")
    if settings["texture"] and mesh.uv_layers.active is not None:
        # The texture is baked on the active UV map, so that it maps back onto this mesh; where those
        # UVs cannot be used agmap makes an atlas, which comes back as AG_atlas.
        loop_uv = _array(mesh.uv_layers.active.data, "uv", np.float32, 2).reshape(-1, 2)
        corner_uv = loop_uv[part.tri_loops].copy()
        corner_uv[:, 1] = 1.0 - corner_uv[:, 1]  # Blender's v points up, glTF's down
        vertex_of_corner, original, vertex_uv = exchange.split_corner_uvs(len(co), tri_verts, corner_uv)
        exchange.write_glb(part.input, obj.name, co[original], vertex_of_corner.reshape(-1, 3), vertex_uv)
    else:
        exchange.write_glb(part.input, obj.name, co, tri_verts.reshape(-1, 3))
    part.options = exchange.job_options(settings, sources, source_points,
                                        {"curves_json": part.curves, "texture": part.texture, "report": part.report})


def _targets(context):
    active = context.active_object
    objs = [o for o in context.selected_objects if o.type == "MESH"]
    if active is not None and active.type == "MESH" and active not in objs:
        objs.insert(0, active)
    elif active in objs:
        objs.remove(active)
        objs.insert(0, active)
    return objs


def prepare(op, context):
    objs = _targets(context)
    if not objs:
        raise JobError("no mesh is selected")
    runtime.refresh(context)
    binary = runtime.state["binary"]
    if binary is None:
        raise JobError("the agmap binary was not found (looked in: %s): set its path in the addon's preferences"
                       % "; ".join(runtime.state["looked"]))
    settings = _settings_dict(op)
    job = Job()
    job.settings = settings
    job.was_edit = context.mode == "EDIT_MESH"
    try:
        if job.was_edit:
            # Edit Mode keeps the mesh in a BMesh: the mesh's arrays are stale or empty until Object Mode.
            bpy.ops.object.mode_set(mode="OBJECT")
        for k, obj in enumerate(objs):
            part = Part(job.folder, k, obj)
            mesh = obj.data
            if settings["apply_modifiers"]:
                evaluated = obj.evaluated_get(context.evaluated_depsgraph_get())
                mesh = bpy.data.meshes.new_from_object(evaluated)
                if len(mesh.vertices) != len(obj.data.vertices):
                    part.new_mesh = mesh
                else:
                    bpy.data.meshes.remove(mesh)
                    mesh = obj.data
            _export(part, obj, mesh, settings, context)
            job.parts.append(part)
    except JobError:
        for part in job.parts:
            if part.new_mesh is not None:
                bpy.data.meshes.remove(part.new_mesh)
        job.cleanup()
        raise
    finally:
        if job.was_edit:
            bpy.ops.object.mode_set(mode="EDIT")
    prefs = runtime.preferences(context)
    threads = prefs.threads if prefs is not None else 0
    if len(job.parts) == 1:
        p = job.parts[0]
        job.command = exchange.bake_command(binary, p.input, p.output, p.options,
                                            threads if runtime.state["threads_bake"] else 0)
    else:
        exchange.write_manifest(job.manifest, [(p.input, p.output, p.options) for p in job.parts])
        job.command = exchange.batch_command(binary, job.manifest, threads if runtime.state["threads_batch"] else 0) + [
            "--report", job.batch_report]
    runtime.state["last_command"] = list(job.command)
    return job


def _curve_object(name, parent, polylines, collection):
    count = sum(len(points) for points, _, _ in polylines)
    co = np.zeros((count, 3), np.float32)
    values = np.full(count, -1.0, np.float32)
    edges = []
    first = 0
    for points, vals, closed in polylines:
        n = len(points)
        if n:
            co[first:first + n] = np.asarray(points, np.float32).reshape(-1, 3)
            if len(vals) == n:
                v = np.asarray([x if x is not None else -1.0 for x in vals], np.float64)
                values[first:first + n] = np.where(np.isfinite(v), v, -1.0)
            k = np.arange(first, first + n - 1)
            edges.append(np.stack([k, k + 1], axis=1))
            if closed and n > 2:
                edges.append(np.array([[first + n - 1, first]]))
        first += n
    edges = np.concatenate(edges).astype(LOOP_INDEX) if edges else np.zeros((0, 2), LOOP_INDEX)
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(count)
    mesh.vertices.foreach_set("co", co.reshape(-1))
    mesh.edges.add(len(edges))
    mesh.edges.foreach_set("vertices", edges.reshape(-1))
    if count:
        mesh.attributes.new("ag_distance", "FLOAT", "POINT").data.foreach_set("value", values)
    mesh.update()
    ob = bpy.data.objects.get(name)
    if ob is not None:
        old = ob.data
        ob.data = mesh
        if old is not None and old.users == 0:
            bpy.data.meshes.remove(old)
    else:
        ob = bpy.data.objects.new(name, mesh)
        collection.objects.link(ob)
    ob.parent = parent
    ob.matrix_parent_inverse = mathutils.Matrix.Identity(4)
    ob.matrix_basis = mathutils.Matrix.Identity(4)
    return ob


def _attribute(mesh, name, data_type):
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.domain != "POINT" or attr.data_type != data_type):
        mesh.attributes.remove(attr)
        attr = None
    return attr if attr is not None else mesh.attributes.new(name, data_type, "POINT")


def _atlas_uvs(part, mesh, glb, uv_set):
    """agmap's atlas as the UV map AG_atlas. The triangles we sent are the mesh's loop triangles, so
    each corner's atlas UV lands on its loop. Returns the number of polygons an atlas seam cuts
    (their loops cannot hold two UVs; the image lines up everywhere else)."""
    corner_uv = exchange.read_corner_uvs(glb, uv_set, len(part.tri_loops))
    loop_uv = np.zeros((len(mesh.loops), 2), np.float32)
    loop_uv[part.tri_loops] = corner_uv
    layer = mesh.uv_layers.get(ATLAS_UV_NAME)
    if layer is None:
        if len(mesh.uv_layers) >= 8:
            raise JobError("%s has 8 UV maps, Blender's limit: remove one for %s" % (mesh.name, ATLAS_UV_NAME))
        layer = mesh.uv_layers.new(name=ATLAS_UV_NAME, do_init=False)
    layer.data.foreach_set("uv", loop_uv.reshape(-1))
    differs = np.any(np.abs(loop_uv[part.tri_loops] - corner_uv) > 1e-7, axis=1).reshape(-1, 3).any(axis=1)
    return int(len(np.unique(part.tri_polygons[differs])))


def finish_part(job, part, context):
    """Reads one part's outputs into Blender. Returns (target, made, warnings)."""
    source = bpy.data.objects[part.object_name]
    glb = exchange.Glb(part.output)
    values, reached = exchange.read_map(glb, part.vertex_count)
    report = exchange.read_report(part.report)
    warnings = []
    target = source
    if part.new_mesh is not None:
        target = bpy.data.objects.new(source.name + "_AG", part.new_mesh)
        context.collection.objects.link(target)
        target.matrix_world = source.matrix_world.copy()
    mesh = target.data
    _attribute(mesh, "ag_distance", "FLOAT").data.foreach_set("value", values)
    _attribute(mesh, "ag_reached", "BOOLEAN").data.foreach_set("value", reached)
    colours = mesh.color_attributes.get("ag_distance_color")
    if colours is None:
        colours = mesh.color_attributes.new("ag_distance_color", "FLOAT_COLOR", "POINT")
    colours.data.foreach_set("color", exchange.colours_of(values, reached).reshape(-1))
    mesh.update()
    # agmap names the mesh (our .glb's mesh is named after the object) in its warning line.
    said = [l for l in job.messages if "'%s'" % source.name in l]
    partial = exchange.partial_map(reached, report, said)
    if partial:
        if "source-per-part" in runtime.state["specs"] and not job.settings.get("source_per_part"):
            partial += "; 'Source on every part' (agmap --source-per-part) puts a source on each part"
        warnings.append("%s: %s" % (target.name, partial))

    made = []
    if os.path.isfile(part.curves):
        by_kind = exchange.read_curves(part.curves)
        if by_kind:
            everything = [c for kind in sorted(by_kind) for c in by_kind[kind]]
            holder = _curve_object(target.name + "_AG_curves", target, everything, context.collection)
            made.append(holder.name)
            for kind in sorted(by_kind):
                made.append(_curve_object("%s_AG_%s" % (target.name, kind), holder, by_kind[kind],
                                          context.collection).name)
    if part.texture and os.path.isfile(part.texture):
        name = target.name + "_AG_distance"
        image = bpy.data.images.load(part.texture, check_existing=False)
        image.colorspace_settings.name = "Non-Color"  # distances, not colours: no sRGB decoding
        image.pack()
        old = bpy.data.images.get(name)
        if old is not None and old != image:
            # A rerun replaces the previous image everywhere it is used (materials keep working)
            # instead of piling up Name.001, Name.002, ...
            old.user_remap(image)
            bpy.data.images.remove(old)
        image.name = name
        made.append(image.name)
        uv_set, atlas_reason = exchange.texture_info(report)
        if atlas_reason is not None:
            cut = _atlas_uvs(part, mesh, glb, uv_set)
            made.append("UV map " + ATLAS_UV_NAME)
            text = ("%s: the texture is on agmap's own UV atlas (the active UV map %s), brought back as the UV "
                    "map %s: use that UV map with the image" % (target.name, atlas_reason, ATLAS_UV_NAME))
            if cut:
                text += "; %d polygons are cut by atlas seams and show a seam inside" % cut
            warnings.append(text)
    return target, made, warnings


def _batch_errors(job):
    """{input path: error} of the jobs `agmap batch` reports as failed."""
    doc = exchange.read_report(job.batch_report)
    return {j.get("input"): j.get("error") or "failed" for j in doc.get("jobs", []) if j.get("status") == "failed"}


def finish(job, context):
    """Every part's results; a part that failed is a warning when others succeeded."""
    if job.was_edit:
        bpy.ops.object.mode_set(mode="OBJECT")
    try:
        failed = _batch_errors(job) if len(job.parts) > 1 else {}
        results, warnings = [], []
        for part in job.parts:
            if part.input in failed or not os.path.isfile(part.output):
                warnings.append("%s: %s" % (part.object_name, failed.get(part.input, "agmap wrote no result")))
                continue
            target, made, w = finish_part(job, part, context)
            results.append((target, made))
            warnings.extend(w)
        if not results:
            raise JobError("; ".join(warnings) or "agmap wrote no result")
        return results, warnings
    finally:
        if job.was_edit:
            bpy.ops.object.mode_set(mode="EDIT")


class ComputeBase:
    """Compute the anisotropic geodesic map of the selected meshes with agmap"""

    bl_idname = "agmap.compute"
    bl_label = "Compute AG map"
    bl_options = {"REGISTER", "UNDO"}

    _job = None
    _timer = None

    @classmethod
    def poll(cls, context):
        return any(o.type == "MESH" for o in context.selected_objects) or (
            context.active_object is not None and context.active_object.type == "MESH")

    def _fail(self, context, message):
        context.window_manager.agmap_status = "failed: " + message
        self.report({"ERROR"}, "agmap: " + message)
        return {"CANCELLED"}

    def _done(self, context, job, returncode):
        try:
            if returncode != 0 and (len(job.parts) == 1 or not os.path.isfile(job.batch_report)):
                return self._fail(context, exchange.error_text(job.messages, returncode))
            results, warnings = finish(job, context)
        except (JobError, OSError, ValueError, KeyError) as e:
            return self._fail(context, str(e))
        finally:
            job.cleanup()
        names = ", ".join(t.name for t, _ in results)
        made = [m for _, ms in results for m in ms]
        status = "done: ag_distance and ag_reached on %s" % names
        if made:
            status += " (%s)" % ", ".join(made)
        for w in warnings:
            status += "; warning: " + w
            self.report({"WARNING"}, "agmap: " + w)
        context.window_manager.agmap_status = status
        context.window_manager.agmap_partial = any("unreached" in w for w in warnings)
        self.report({"INFO"}, "agmap: map on %s (%s)" % (names, ", ".join(made) or "no curves"))
        return {"FINISHED"}

    def execute(self, context):
        try:
            job = prepare(self, context)
        except JobError as e:
            return self._fail(context, str(e))
        try:
            run = subprocess.run(job.command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        except OSError as e:
            job.cleanup()
            return self._fail(context, "cannot run %s: %s" % (job.command[0], e))
        job.messages = [l for l in (run.stderr.splitlines() + run.stdout.splitlines())
                        if l.strip() and exchange.parse_progress(l) is None]
        return self._done(context, job, run.returncode)

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        try:
            job = prepare(self, context)
            job.process = subprocess.Popen(job.command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        except JobError as e:
            return self._fail(context, str(e))
        except OSError as e:
            return self._fail(context, "cannot run agmap: %s" % e)

        # agmap prints progress lines on stdout and its one-line error (and warnings) on stderr.
        def pump(stream, sink):
            for line in stream:
                sink.put(line)
        job.pumps = [threading.Thread(target=pump, args=(stream, job.lines), daemon=True)
                     for stream in (job.process.stdout, job.process.stderr)]
        for t in job.pumps:
            t.start()
        self._job = job
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _stop(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        context.workspace.status_text_set(None)

    def _drain(self, context, job):
        while not job.lines.empty():
            line = job.lines.get_nowait()
            p = exchange.parse_progress(line)
            if p is None:
                if line.strip():
                    job.messages.append(line)
                continue
            job.progress = p[0]
            context.workspace.status_text_set("agmap: %d%% %s" % (int(p[0] * 100), p[1]))
            context.window_manager.progress_update(int(p[0] * 100))

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC":
            job.process.kill()
            job.process.wait()
            self._stop(context)
            job.cleanup()
            return self._fail(context, "cancelled")
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        self._drain(context, job)
        if job.process.poll() is None:
            return {"PASS_THROUGH"}
        job.process.wait()
        for t in job.pumps:
            t.join(timeout=5)
        self._drain(context, job)
        self._stop(context)
        return self._done(context, job, job.process.returncode)


def make_compute_class(annotations):
    return type("AGMAP_OT_compute", (ComputeBase, bpy.types.Operator), {"__annotations__": annotations,
                                                                         "__doc__": ComputeBase.__doc__})
