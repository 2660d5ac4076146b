"""The settings the panel shows and the operator takes: one definition for both."""

import bpy

METRICS = [
    ("euclidean", "Euclidean", "Isotropic geodesic distance"),
    ("curvature", "Curvature", "Fast along low normal curvature (f1, eq. 7)"),
    ("curvature-variation", "Curvature variation", "Fast along constant curvature (f2, eq. 9)"),
]
SOURCES = [
    ("SELECTED", "Selected vertices", "The vertices selected in Edit Mode"),
    ("GROUP", "Vertex group", "The vertices of a vertex group (weight above 0.5)"),
    ("CURSOR", "3D cursor", "The vertex nearest to the 3D cursor"),
]


def settings_annotations():
    """The properties shared by the scene settings and the operator."""
    return {
        "metric": bpy.props.EnumProperty(name="Speed", items=METRICS, default="curvature"),
        "use_b": bpy.props.BoolProperty(name="Set B", description="Give B instead of an anisotropy ratio", default=False),
        "b": bpy.props.FloatProperty(name="B", description="Dimensionless B (relative to the bounding-box diagonal)",
                                     default=1.0, min=0.0),
        "anisotropy": bpy.props.FloatProperty(name="Anisotropy", description="Anisotropy ratio gamma the speed reaches",
                                              default=4.0, min=1.0, max=100.0),
        "sources": bpy.props.EnumProperty(name="Sources", items=SOURCES, default="SELECTED"),
        "vertex_group": bpy.props.StringProperty(name="Vertex group", default=""),
        "apply_modifiers": bpy.props.BoolProperty(name="Apply modifiers", default=False),
        "isocontours": bpy.props.IntProperty(name="Isocontours", default=0, min=0, max=1000),
        "paths": bpy.props.IntProperty(name="Paths", default=0, min=0, max=10000),
        "offsets": bpy.props.IntProperty(name="Offset curves", default=0, min=0, max=1000),
        "medial_axis": bpy.props.BoolProperty(name="Medial axis", default=False),
        "ridges": bpy.props.BoolProperty(name="Ridges", default=False),
        "valleys": bpy.props.BoolProperty(name="Valleys", default=False),
        "texture": bpy.props.BoolProperty(name="Texture", description="Bake the map into a texture", default=False),
        "texture_size": bpy.props.IntProperty(name="Texture size", default=1024, min=16, max=16384),
    }


SETTING_NAMES = tuple(settings_annotations().keys())


class AgmapSettings(bpy.types.PropertyGroup):
    __annotations__ = settings_annotations()
