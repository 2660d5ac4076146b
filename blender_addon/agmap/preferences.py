import shutil

import bpy


def addon_name():
    return __package__


class AgmapPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    binary_path: bpy.props.StringProperty(
        name="agmap binary",
        description="Path of the agmap executable; empty: found on PATH",
        subtype="FILE_PATH",
        default="",
    )

    def draw(self, context):
        self.layout.prop(self, "binary_path")


def binary(context):
    """The agmap executable to run, or None when there is none."""
    prefs = context.preferences.addons[addon_name()].preferences
    path = bpy.path.abspath(prefs.binary_path) if prefs.binary_path else ""
    if path:
        return path
    return shutil.which("agmap")
