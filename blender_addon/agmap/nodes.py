"""A Geometry Nodes group that draws isolines of ag_distance on the mesh, so artists get lines
without writing nodes: the levels k * Spacing, traced exactly through every triangle (the crossing
points on its edges, linear along each edge, as agmap's own isocontours), joined into curves and
drawn as tubes of radius Thickness with the material AG isoline, on top of the mesh. Unreached
vertices (ag_distance -1) get none. One level per triangle: a Spacing smaller than the map's change
across one triangle leaves gaps (agmap's --isocontours has no such limit)."""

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


def _in(node, name, k=0):
    return [s for s in node.inputs if s.enabled and s.name == name][k]


def _out(node, name=None):
    return next(s for s in node.outputs if s.enabled and (name is None or s.name == name))


def isoline_group():
    """The node group, made on first use and reused after.

    Per triangle (after Triangulate and Split Edges every vertex belongs to one triangle): its
    first level above its minimum, L = Spacing * (floor(min / Spacing) + 1); if L <= max, one vertex ("lone") lies on one side
    of L and two on the other. Each vertex moves to the crossing of L on its edge towards the next
    vertex if that one lies on the other side, else towards the previous one: the lone vertex and
    its successor land on the same crossing, the third on the other, so the triangle becomes the
    isoline's segment through it. Triangles without a crossing are deleted, the faces dropped,
    coincident crossings merged, and the edges become curves."""
    group = bpy.data.node_groups.get(GROUP_NAME)
    if group is not None:
        return group
    group = bpy.data.node_groups.new(GROUP_NAME, "GeometryNodeTree")
    _socket(group, "INPUT", "NodeSocketGeometry", "Geometry")
    _socket(group, "INPUT", "NodeSocketFloat", "Spacing", 0.1, 1e-6)
    _socket(group, "INPUT", "NodeSocketFloat", "Thickness", 0.003, 0.0)
    _socket(group, "INPUT", "NodeSocketMaterial", "Material")
    _socket(group, "OUTPUT", "NodeSocketGeometry", "Geometry")
    n, link = group.nodes, group.links.new

    def node(kind, **props):
        x = n.new(kind)
        for k, v in props.items():
            setattr(x, k, v)
        return x

    def math(op, a, b=None):
        m = node("ShaderNodeMath", operation=op)
        for k, v in enumerate((a, b)):
            if v is None:
                continue
            if isinstance(v, (int, float)):
                m.inputs[k].default_value = v
            else:
                link(v, m.inputs[k])
        return m.outputs[0]

    gin, gout = node("NodeGroupInput"), node("NodeGroupOutput")
    tri = node("GeometryNodeTriangulate")
    split = node("GeometryNodeSplitEdges")
    link(gin.outputs["Geometry"], tri.inputs["Mesh"])
    link(tri.outputs["Mesh"], split.inputs["Mesh"])

    dist = node("GeometryNodeInputNamedAttribute", data_type="FLOAT")
    dist.inputs["Name"].default_value = "ag_distance"
    pos = node("GeometryNodeInputPosition")
    corner = node("GeometryNodeCornersOfVertex")

    def neighbour(offset):
        """(value, position) of the vertex `offset` corners further in this vertex's triangle."""
        off = node("GeometryNodeOffsetCornerInFace")
        link(_out(corner, "Corner Index"), _in(off, "Corner Index"))
        _in(off, "Offset").default_value = offset
        vert = node("GeometryNodeVertexOfCorner")
        link(_out(off), _in(vert, "Corner Index"))
        got = []
        for kind, field in (("FLOAT", _out(dist)), ("FLOAT_VECTOR", _out(pos))):
            at = node("GeometryNodeFieldAtIndex", domain="POINT", data_type=kind)
            link(_out(vert), _in(at, "Index"))
            link(field, _in(at, "Value"))
            got.append(_out(at))
        return got

    (b, pb), (c, pc) = neighbour(1), neighbour(2)
    a, pa = _out(dist), _out(pos)
    spacing = gin.outputs["Spacing"]
    lo = math("MINIMUM", math("MINIMUM", a, b), c)
    hi = math("MAXIMUM", math("MAXIMUM", a, b), c)
    # The first level strictly above the triangle's minimum (so none at a source, value 0).
    level = math("MULTIPLY", math("ADD", math("FLOOR", math("DIVIDE", lo, spacing)), 1.0), spacing)

    def above(x):
        cmp = node("FunctionNodeCompare", data_type="FLOAT", operation="GREATER_EQUAL")
        link(x, _in(cmp, "A"))
        link(level, _in(cmp, "B"))
        return _out(cmp)

    differs = node("FunctionNodeBooleanMath", operation="XOR")
    link(above(a), differs.inputs[0])
    link(above(b), differs.inputs[1])
    # Towards the next vertex when it is across the level, else towards the previous one.
    wv = node("GeometryNodeSwitch", input_type="FLOAT")
    link(_out(differs), _in(wv, "Switch"))
    link(c, _in(wv, "False"))
    link(b, _in(wv, "True"))
    wp = node("GeometryNodeSwitch", input_type="VECTOR")
    link(_out(differs), _in(wp, "Switch"))
    link(pc, _in(wp, "False"))
    link(pb, _in(wp, "True"))
    t = math("DIVIDE", math("SUBTRACT", level, a), math("SUBTRACT", _out(wv), a))
    towards = node("ShaderNodeVectorMath", operation="SUBTRACT")
    link(_out(wp), towards.inputs[0])
    link(pa, towards.inputs[1])
    step = node("ShaderNodeVectorMath", operation="SCALE")
    link(towards.outputs[0], step.inputs[0])
    link(t, step.inputs["Scale"])

    # A triangle crosses its level when every vertex is reached (>= 0) and the level is at most its
    # max (a level through a vertex is drawn by the triangles below it, through that vertex).
    crosses = node("FunctionNodeBooleanMath", operation="AND")
    link(above(hi), crosses.inputs[0])
    link(math("GREATER_THAN", lo, -0.5), crosses.inputs[1])
    # The crossing is stored first and set after: Set Position reading neighbours' positions (Field
    # at Index) while it moves them gave points off every level in Blender 3.4.
    target = node("ShaderNodeVectorMath", operation="ADD")
    link(pa, target.inputs[0])
    link(step.outputs[0], target.inputs[1])
    store = node("GeometryNodeStoreNamedAttribute", data_type="FLOAT_VECTOR", domain="POINT")
    store.inputs["Name"].default_value = "ag_isoline_point"
    link(split.outputs["Mesh"], store.inputs["Geometry"])
    link(target.outputs[0], _in(store, "Value"))
    stored = node("GeometryNodeInputNamedAttribute", data_type="FLOAT_VECTOR")
    stored.inputs["Name"].default_value = "ag_isoline_point"
    setpos = node("GeometryNodeSetPosition")
    link(store.outputs[0], setpos.inputs["Geometry"])
    link(_out(crosses), setpos.inputs["Selection"])
    link(_out(stored), setpos.inputs["Position"])
    not_crossing = node("FunctionNodeBooleanMath", operation="NOT")
    link(_out(crosses), not_crossing.inputs[0])
    drop = node("GeometryNodeDeleteGeometry", domain="POINT", mode="ALL")
    link(setpos.outputs[0], drop.inputs["Geometry"])
    link(_out(not_crossing), drop.inputs["Selection"])
    faces = node("GeometryNodeDeleteGeometry", domain="FACE", mode="ONLY_FACE")
    link(drop.outputs[0], faces.inputs["Geometry"])
    merge = node("GeometryNodeMergeByDistance")
    link(faces.outputs[0], merge.inputs["Geometry"])
    # Both triangles of an edge compute its crossing (in float, from either end): 1e-4 spacings merges them.
    link(math("MULTIPLY", spacing, 1e-4), merge.inputs["Distance"])
    to_curve = node("GeometryNodeMeshToCurve")
    link(merge.outputs[0], to_curve.inputs["Mesh"])
    circle = node("GeometryNodeCurvePrimitiveCircle")
    circle.inputs["Resolution"].default_value = 6
    link(gin.outputs["Thickness"], circle.inputs["Radius"])
    tube = node("GeometryNodeCurveToMesh")
    link(to_curve.outputs[0], tube.inputs["Curve"])
    link(_out(circle), tube.inputs["Profile Curve"])
    clean = node("GeometryNodeRemoveAttribute")
    clean.inputs["Name"].default_value = "ag_isoline_point"
    link(tube.outputs[0], clean.inputs["Geometry"])
    setmat = node("GeometryNodeSetMaterial")
    link(clean.outputs[0], setmat.inputs["Geometry"])
    link(gin.outputs["Material"], setmat.inputs["Material"])
    join = node("GeometryNodeJoinGeometry")
    link(setmat.outputs[0], join.inputs[0])
    link(gin.outputs["Geometry"], join.inputs[0])
    link(join.outputs[0], gout.inputs[0])
    for k, x in enumerate(n):
        x.location = (180 * (k % 10), -160 * (k // 10))
    return group


def add_isolines(obj, spacing=None, thickness=None):
    """Adds (or reuses) the modifier AG Isolines on obj; spacing defaults to a tenth of the reached
    range, thickness to 1/400 of the object's size."""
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
    if thickness is None:
        thickness = max(obj.dimensions) / max(obj.scale) / 400 if max(obj.scale) > 0 else 0.003
    mod[ids["Thickness"]] = float(thickness) if thickness > 0 else 0.003
    mod[ids["Material"]] = _material()
    return mod


class AGMAP_OT_add_isolines(bpy.types.Operator):
    """Draw isolines of ag_distance on the active mesh with the Geometry Nodes group AG Isolines"""

    bl_idname = "agmap.add_isolines"
    bl_label = "Add isolines (Geometry Nodes)"
    bl_options = {"REGISTER", "UNDO"}

    spacing: bpy.props.FloatProperty(name="Spacing", description="Distance between isolines; 0: a tenth of the range",
                                     default=0.0, min=0.0)
    thickness: bpy.props.FloatProperty(name="Thickness", description="Tube radius; 0: 1/400 of the object's size",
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
        add_isolines(obj, self.spacing or None, self.thickness or None)
        self.report({"INFO"}, "agmap: %s modifier on %s" % (GROUP_NAME, obj.name))
        return {"FINISHED"}
