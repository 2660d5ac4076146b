"""agmap for Blender: a sidebar panel and a "Compute AG map" button that hand the active mesh to
the agmap binary and bring the map, its curves and its texture back. No geometry is computed in
Python: everything comes from agmap."""

bl_info = {
    "name": "agmap: anisotropic geodesic maps",
    "author": "agmap",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > agmap",
    "description": "Compute anisotropic geodesic maps, isocontours, paths, medial axes, ridges and valleys",
    "category": "Mesh",
}

import bpy

from . import operator, panel, preferences, properties

_classes = (
    preferences.AgmapPreferences,
    properties.AgmapSettings,
    operator.AGMAP_OT_compute,
    panel.AGMAP_PT_panel,
)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.agmap = bpy.props.PointerProperty(type=properties.AgmapSettings)
    bpy.types.WindowManager.agmap_status = bpy.props.StringProperty(name="agmap status", default="")


def unregister():
    del bpy.types.WindowManager.agmap_status
    del bpy.types.Scene.agmap
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
