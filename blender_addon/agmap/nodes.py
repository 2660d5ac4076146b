"""A Geometry Nodes group that draws isolines of ag_distance on the mesh, so artists get stripes
without writing nodes: the faces whose ag_distance lies within Width of a multiple of Spacing are
copied, lifted along their normals by Offset and given the material AG isoline, on top of the mesh.
Unreached vertices (ag_reached False) get none."""

import bpy

GROUP_NAME = "AG Isolines"
MATERIAL_NAME = "AG isoline"


def _socket(group, in_out, kind, name, default=None, lo=None):
    if hasattr(group, "interface"):  # Blender 4.0 and later
        s = group.interface.new_socket(name=name, in_out=in_out, socket_type=kind)
    else:
        s = (group.inputs if in_out == "INPUT" else group.outputs).new(kind, name)
    if default is not None:
        s.default_value = default
    if lo is not None:
        s.min_value = lo
    return s


def _shown(sockets):
    """The socket a node shows: Named Attribute has one output per data type, all called Attribute."""
    return next(s for s in sockets if s.enabled)


def _material():
    mat = bpy.data.materials.get(MATERIAL_NAME)
    if mat is None:
        mat = bpy.data.materials.new(MATERIAL_NAME)
        mat.diffuse_color = (0.02, 0.02, 0.02, 1.0)
        mat.use_nodes = True
        bsdf = mat.node_tree.nodes.get("Principled BSDF")
        if bsdf is not None:
            bsdf.inputs["Base Color"].default_value = (0.02, 0.02, 0.02, 1.0)
            bsdf.inputs["Roughness"].default_value = 0.8
    return mat


def isoline_group():
    """The node group, made on first use and reused after."""
    group = bpy.data.node_groups.get(GROUP_NAME)
    if group is not None:
        return group
    group = bpy.data.node_groups.new(GROUP_NAME, "GeometryNodeTree")
    _socket(group, "INPUT", "NodeSocketGeometry", "Geometry")
    _socket(group, "INPUT", "NodeSocketFloat", "Spacing", 0.1, 1e-6)
    _socket(group, "INPUT", "NodeSocketFloat", "Width", 0.15, 0.0)
    _socket(group, "INPUT", "NodeSocketFloat", "Offset", 0.001, 0.0)
    _socket(group, "INPUT", "NodeSocketMaterial", "Material")
    _socket(group, "OUTPUT", "NodeSocketGeometry", "Geometry")
    n, link = group.nodes, group.links.new

    gin = n.new("NodeGroupInput")
    gout = n.new("NodeGroupOutput")
    dist = n.new("GeometryNodeInputNamedAttribute")
    dist.data_type = "FLOAT"
    dist.inputs["Name"].default_value = "ag_distance"
    reach = n.new("GeometryNodeInputNamedAttribute")
    reach.data_type = "BOOLEAN"
    reach.inputs["Name"].default_value = "ag_reached"

    # Distance to the nearest level in units of Spacing: |d / s - round(d / s)|, compared with Width / 2.
    ratio = n.new("ShaderNodeMath"); ratio.operation = "DIVIDE"
    rounded = n.new("ShaderNodeMath"); rounded.operation = "ROUND"
    off = n.new("ShaderNodeMath"); off.operation = "SUBTRACT"
    absolute = n.new("ShaderNodeMath"); absolute.operation = "ABSOLUTE"
    half = n.new("ShaderNodeMath"); half.operation = "MULTIPLY"; half.inputs[1].default_value = 0.5
    near = n.new("ShaderNodeMath"); near.operation = "LESS_THAN"
    both = n.new("FunctionNodeBooleanMath"); both.operation = "AND"
    link(_shown(dist.outputs), ratio.inputs[0])
    link(gin.outputs["Spacing"], ratio.inputs[1])
    link(ratio.outputs[0], rounded.inputs[0])
    link(ratio.outputs[0], off.inputs[0])
    link(rounded.outputs[0], off.inputs[1])
    link(off.outputs[0], absolute.inputs[0])
    link(gin.outputs["Width"], half.inputs[0])
    link(absolute.outputs[0], near.inputs[0])
    link(half.outputs[0], near.inputs[1])
    link(near.outputs[0], both.inputs[0])
    link(_shown(reach.outputs), both.inputs[1])

    # The faces near a level (the point field read on faces: true when the face's corners average in).
    sep = n.new("GeometryNodeSeparateGeometry"); sep.domain = "FACE"
    link(gin.outputs["Geometry"], sep.inputs["Geometry"])
    link(both.outputs[0], sep.inputs["Selection"])
    normal = n.new("GeometryNodeInputNormal")
    lift = n.new("ShaderNodeVectorMath"); lift.operation = "SCALE"
    link(normal.outputs[0], lift.inputs[0])
    link(gin.outputs["Offset"], lift.inputs["Scale"])
    setpos = n.new("GeometryNodeSetPosition")
    link(sep.outputs["Selection"], setpos.inputs["Geometry"])
    link(lift.outputs[0], setpos.inputs["Offset"])
    setmat = n.new("GeometryNodeSetMaterial")
    link(setpos.outputs[0], setmat.inputs["Geometry"])
    link(gin.outputs["Material"], setmat.inputs["Material"])
    join = n.new("GeometryNodeJoinGeometry")
    link(setmat.outputs[0], join.inputs[0])
    link(gin.outputs["Geometry"], join.inputs[0])
    link(join.outputs[0], gout.inputs[0])
    for k, node in enumerate(n):
        node.location = (200 * (k % 8), -150 * (k // 8))
    return group


def add_isolines(obj, spacing=None):
    """Adds (or reuses) the modifier AG Isolines on obj; spacing defaults to a tenth of the reached range."""
    group = isoline_group()
    mod = obj.modifiers.get(GROUP_NAME)
    if mod is None:
        mod = obj.modifiers.new(GROUP_NAME, "NODES")
    mod.node_group = group
    if spacing is None:
        attr = obj.data.attributes.get("ag_distance")
        top = max((d.value for d in attr.data), default=0.0) if attr is not None else 0.0
        spacing = top / 10 if top > 0 else 0.1
    ids = {}
    if hasattr(group, "interface"):
        for item in group.interface.items_tree:
            if getattr(item, "in_out", None) == "INPUT":
                ids[item.name] = item.identifier
    else:
        ids = {s.name: s.identifier for s in group.inputs}
    mod[ids["Spacing"]] = float(spacing)
    mod[ids["Material"]] = _material()
    return mod


class AGMAP_OT_add_isolines(bpy.types.Operator):
    """Draw isolines of ag_distance on the active mesh with the Geometry Nodes group AG Isolines"""

    bl_idname = "agmap.add_isolines"
    bl_label = "Add isolines (Geometry Nodes)"
    bl_options = {"REGISTER", "UNDO"}

    spacing: bpy.props.FloatProperty(name="Spacing", description="Distance between isolines; 0: a tenth of the range",
                                     default=0.0, min=0.0)

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def execute(self, context):
        obj = context.active_object
        if obj.data.attributes.get("ag_distance") is None:
            self.report({"ERROR"}, "agmap: %s has no ag_distance: compute the AG map first" % obj.name)
            return {"CANCELLED"}
        add_isolines(obj, self.spacing or None)
        self.report({"INFO"}, "agmap: %s modifier on %s" % (GROUP_NAME, obj.name))
        return {"FINISHED"}
