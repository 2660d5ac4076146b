"""agmap for Blender: a sidebar panel and a "Compute AG map" button that hand the selected meshes
to the agmap binary and bring the map, its curves and its texture back. No geometry is computed in
Python: everything comes from agmap. The same folder is a legacy add-on (bl_info, Blender 3.4 and
later) and a Blender 4.2+ extension (blender_manifest.toml beside this file)."""

bl_info = {
    "name": "agmap: anisotropic geodesic maps",
    "author": "agmap",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > agmap",
    "description": "Compute anisotropic geodesic maps, isocontours, paths, medial axes, ridges and valleys",
    "category": "Mesh",
}

import bpy

from . import nodes, operator, panel, preferences, properties, runtime

_fixed = (preferences.AgmapPreferences, panel.AGMAP_PT_panel, nodes.AGMAP_OT_add_isolines)
_dynamic = []  # the settings and the operator: their ranges and defaults come from the binary


class AGMAP_OT_refresh(bpy.types.Operator):
    """Look for agmap again and read its option table"""

    bl_idname = "agmap.refresh"
    bl_label = "Look for agmap again"

    def execute(self, context):
        runtime.state["key"] = None
        reload_settings(context)
        return {"FINISHED"}


def _register_dynamic():
    specs = runtime.state["specs"]
    annotations = properties.settings_annotations(specs)
    settings = properties.make_settings_class(specs)
    compute = operator.make_compute_class(properties.settings_annotations(specs))
    for cls in (settings, compute):
        bpy.utils.register_class(cls)
        _dynamic.append(cls)
    bpy.types.Scene.agmap = bpy.props.PointerProperty(type=settings)
    return annotations


def _unregister_dynamic():
    if hasattr(bpy.types.Scene, "agmap"):
        del bpy.types.Scene.agmap
    while _dynamic:
        bpy.utils.unregister_class(_dynamic.pop())


def reload_settings(context=None):
    """Reads the option table of the (new) binary and registers the settings again; the scene's
    values are kept by name."""
    if runtime.refresh(context) or not _dynamic:
        _unregister_dynamic()
        _register_dynamic()


def register():
    bpy.utils.register_class(preferences.AgmapPreferences)
    for cls in _fixed[1:] + (AGMAP_OT_refresh,):
        bpy.utils.register_class(cls)
    bpy.types.WindowManager.agmap_status = bpy.props.StringProperty(name="agmap status", default="")
    bpy.types.WindowManager.agmap_partial = bpy.props.BoolProperty(name="agmap partial map", default=False)
    runtime.state["key"] = None
    runtime.refresh()
    _register_dynamic()


def unregister():
    _unregister_dynamic()
    del bpy.types.WindowManager.agmap_partial
    del bpy.types.WindowManager.agmap_status
    for cls in reversed(_fixed[1:] + (AGMAP_OT_refresh,)):
        bpy.utils.unregister_class(cls)
    bpy.utils.unregister_class(preferences.AgmapPreferences)
