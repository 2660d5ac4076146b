"""bpy.ops.agmap.compute(): run agmap on the active mesh and bring the results back by vertex
index. From the UI it runs in the background of Blender's event loop (a modal operator polling
the process on a timer); from scripts and in background mode it runs to the end before returning."""

import math
import os
import queue
import shutil
import subprocess
import tempfile
import threading

import bpy
import mathutils

from . import exchange, preferences
from .properties import SETTING_NAMES, settings_annotations


class JobError(Exception):
    pass


class Job:
    """One run of agmap: its files, its command line and where the results go."""

    def __init__(self):
        self.folder = tempfile.mkdtemp(prefix="agmap-blender-")
        self.obj_path = os.path.join(self.folder, "mesh.obj")
        self.glb_path = os.path.join(self.folder, "out.glb")
        self.dump_path = os.path.join(self.folder, "values.txt")
        self.curves_path = os.path.join(self.folder, "curves.json")
        self.texture_path = None
        self.report_path = os.path.join(self.folder, "report.json")
        self.warnings = []           # sentences for the user, reported when the job finishes
        self.command = []
        self.vertex_count = 0
        self.target_name = ""        # the object that receives the attribute
        self.source_object = ""
        self.new_mesh = None         # an evaluated copy when modifiers change the vertex count
        self.process = None
        self.lines = queue.Queue()
        self.progress = 0.0

    def cleanup(self):
        shutil.rmtree(self.folder, ignore_errors=True)


def _settings_dict(op):
    return {name: getattr(op, name) for name in SETTING_NAMES}


def _sources(context, obj, settings):
    mesh = obj.data
    if settings["sources"] == "SELECTED":
        picked = [v.index for v in mesh.vertices if v.select]
        if not picked:
            raise JobError("no vertex is selected: select source vertices in Edit Mode")
        return picked
    if settings["sources"] == "GROUP":
        group = obj.vertex_groups.get(settings["vertex_group"])
        if group is None:
            raise JobError("the object has no vertex group '%s'" % settings["vertex_group"])
        picked = []
        for v in mesh.vertices:
            for g in v.groups:
                if g.group == group.index and g.weight > 0.5:
                    picked.append(v.index)
        if not picked:
            raise JobError("the vertex group '%s' has no vertex with weight above 0.5" % group.name)
        return picked
    local = obj.matrix_world.inverted() @ context.scene.cursor.location
    best = min(mesh.vertices, key=lambda v: (v.co - local).length_squared, default=None)
    if best is None:
        raise JobError("the mesh has no vertices")
    return [best.index]


def prepare(op, context):
    obj = context.active_object
    if obj is None or obj.type != "MESH":
        raise JobError("the active object is not a mesh")
    binary = preferences.binary(context)
    if not binary or not os.path.isfile(binary) or not os.access(binary, os.X_OK):
        raise JobError("the agmap binary was not found (%s): set its path in the addon's preferences"
                       % (binary or "not on PATH"))
    if obj.mode == "EDIT":
        obj.update_from_editmode()
    settings = _settings_dict(op)
    sources = _sources(context, obj, settings)

    job = Job()
    job.source_object = obj.name
    mesh = obj.data
    source_points = []
    if settings["apply_modifiers"]:
        evaluated = obj.evaluated_get(context.evaluated_depsgraph_get())
        mesh = bpy.data.meshes.new_from_object(evaluated)
        if len(mesh.vertices) != len(obj.data.vertices):
            # The modifiers changed the topology: the sources become points, the results a new object.
            source_points = [tuple(obj.data.vertices[i].co) for i in sources]
            sources = []
            job.new_mesh = mesh
        else:
            bpy.data.meshes.remove(mesh)
            mesh = obj.data
    if not mesh.polygons:
        job.cleanup()
        raise JobError("the mesh '%s' has no faces" % obj.name)
    job.vertex_count = len(mesh.vertices)
    uvs = None
    if settings["texture"] and mesh.uv_layers.active is not None:
        # The texture is baked on the active UV map, so that it maps back onto this mesh. In Edit
        # Mode the mesh's loop layers are empty (they live in the edit BMesh), so read them in
        # Object Mode and go back.
        in_edit = mesh == obj.data and obj.mode == "EDIT"
        if in_edit:
            bpy.ops.object.mode_set(mode="OBJECT")
        try:
            layer = mesh.uv_layers.active.data
            uvs = [[tuple(layer[li].uv) for li in p.loop_indices] for p in mesh.polygons]
        finally:
            if in_edit:
                bpy.ops.object.mode_set(mode="EDIT")
    exchange.write_obj(job.obj_path, [tuple(v.co) for v in mesh.vertices],
                       [tuple(p.vertices) for p in mesh.polygons], uvs)
    if settings["texture"]:
        job.texture_path = os.path.join(job.folder, "distance.png")
    job.command = exchange.command_line(binary, job.obj_path, job.glb_path, settings, sources, source_points,
                                        job.dump_path, job.curves_path, job.texture_path,
                                        job.report_path if job.texture_path else None)
    return job


def _curve_object(name, parent, polylines, collection):
    verts, edges, values = [], [], []
    for points, vals, closed in polylines:
        first = len(verts)
        verts.extend(tuple(p) for p in points)
        values.extend(vals if len(vals) == len(points) else [float("nan")] * len(points))
        for k in range(len(points) - 1):
            edges.append((first + k, first + k + 1))
        if closed and len(points) > 2:
            edges.append((first + len(points) - 1, first))
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, edges, [])
    if verts:
        attr = mesh.attributes.new("ag_distance", "FLOAT", "POINT")
        attr.data.foreach_set("value", [v if math.isfinite(v) else float("nan") for v in values])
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


def finish(job, context):
    """Reads agmap's outputs into Blender; raises JobError with agmap's message on failure."""
    source = bpy.data.objects[job.source_object]
    values = exchange.read_values(job.dump_path, job.vertex_count)
    target = source
    if job.new_mesh is not None:
        target = bpy.data.objects.new(source.name + "_AG", job.new_mesh)
        context.collection.objects.link(target)
        target.matrix_world = source.matrix_world.copy()
    was_edit = target.mode == "EDIT"
    if was_edit:
        bpy.ops.object.mode_set(mode="OBJECT")
    mesh = target.data
    attr = mesh.attributes.get("ag_distance")
    if attr is not None and (attr.domain != "POINT" or attr.data_type != "FLOAT"):
        mesh.attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.attributes.new("ag_distance", "FLOAT", "POINT")
    attr.data.foreach_set("value", [v if math.isfinite(v) else float("nan") for v in values])
    finite = [v for v in values if math.isfinite(v)]
    lo, hi = (min(finite), max(finite)) if finite else (0.0, 1.0)
    colours = mesh.color_attributes.get("ag_distance_color")
    if colours is None:
        colours = mesh.color_attributes.new("ag_distance_color", "FLOAT_COLOR", "POINT")
    flat = []
    for v in values:
        flat.extend(exchange.colour_of(v, lo, hi))
    colours.data.foreach_set("color", flat)
    mesh.update()

    made = []
    if os.path.isfile(job.curves_path):
        by_kind = exchange.read_curves(job.curves_path)
        if by_kind:
            everything = [c for kind in sorted(by_kind) for c in by_kind[kind]]
            holder = _curve_object(target.name + "_AG_curves", target, everything, context.collection)
            made.append(holder.name)
            for kind in sorted(by_kind):
                made.append(_curve_object("%s_AG_%s" % (target.name, kind), holder, by_kind[kind],
                                          context.collection).name)
    if job.texture_path and os.path.isfile(job.texture_path):
        name = target.name + "_AG_distance"
        image = bpy.data.images.load(job.texture_path, check_existing=False)
        image.pack()
        old = bpy.data.images.get(name)
        if old is not None and old != image:
            # A rerun replaces the previous image everywhere it is used (materials keep working)
            # instead of piling up Name.001, Name.002, ...
            old.user_remap(image)
            bpy.data.images.remove(old)
        image.name = name
        made.append(image.name)
        job.warnings.extend(exchange.texture_warnings(job.report_path))
    if was_edit:
        bpy.ops.object.mode_set(mode="EDIT")
    return target, made


def _error_text(stderr_lines, returncode):
    lines = [l for l in stderr_lines if l.strip() and exchange.parse_progress(l) is None]
    if lines:
        return lines[-1].strip()
    return "agmap failed with exit code %d" % returncode


class AGMAP_OT_compute(bpy.types.Operator):
    """Compute the anisotropic geodesic map of the active mesh with agmap"""

    bl_idname = "agmap.compute"
    bl_label = "Compute AG map"
    bl_options = {"REGISTER", "UNDO"}
    __annotations__ = settings_annotations()

    _job = None
    _timer = None

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def _fail(self, context, message):
        context.window_manager.agmap_status = "failed: " + message
        self.report({"ERROR"}, "agmap: " + message)
        return {"CANCELLED"}

    def _done(self, context, job, returncode, stderr_lines):
        try:
            if returncode != 0:
                return self._fail(context, _error_text(stderr_lines, returncode))
            target, made = finish(job, context)
        except (JobError, OSError, ValueError) as e:
            return self._fail(context, str(e))
        finally:
            job.cleanup()
        status = "done: %s" % ", ".join(["ag_distance on " + target.name] + made)
        for w in job.warnings:
            status += "; warning: " + w
            self.report({"WARNING"}, "agmap: " + w)
        context.window_manager.agmap_status = status
        self.report({"INFO"}, "agmap: map on %s (%s)" % (target.name, ", ".join(made) or "no curves"))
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
        return self._done(context, job, run.returncode, run.stderr.splitlines())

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

        # agmap prints progress lines on stdout and its one-line error on stderr.
        def pump(stream, tag, sink):
            for line in stream:
                sink.put((tag, line))
        threading.Thread(target=pump, args=(job.process.stdout, "out", job.lines), daemon=True).start()
        threading.Thread(target=pump, args=(job.process.stderr, "err", job.lines), daemon=True).start()
        self._job = job
        self._stderr = []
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
        while not job.lines.empty():
            tag, line = job.lines.get_nowait()
            if tag == "err":
                self._stderr.append(line)
                continue
            p = exchange.parse_progress(line)
            if p is not None:
                job.progress = p[0]
                context.workspace.status_text_set("agmap: %d%% %s" % (int(p[0] * 100), p[1]))
                context.window_manager.progress_update(int(p[0] * 100))
        if job.process.poll() is None:
            return {"PASS_THROUGH"}
        job.process.wait()
        while not job.lines.empty():
            tag, line = job.lines.get_nowait()
            if tag == "err":
                self._stderr.append(line)
        self._stop(context)
        return self._done(context, job, job.process.returncode, self._stderr)
