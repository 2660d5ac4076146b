import bpy


def _binary_changed(self, context):
    # The option ranges and defaults come from the binary: read them again from the new one.
    from . import reload_settings
    reload_settings(context)


class AgmapPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    binary_path: bpy.props.StringProperty(
        name="agmap binary",
        description="Path of the agmap executable; empty: $AGMAP_BINARY, PATH, then the usual install folders",
        subtype="FILE_PATH",
        default="",
        update=_binary_changed,
    )
    threads: bpy.props.IntProperty(
        name="Threads",
        description="Threads agmap may use (0: every core); leaves cores to Blender",
        default=0,
        min=0,
        max=1024,
    )

    def draw(self, context):
        from . import runtime
        self.layout.prop(self, "binary_path")
        self.layout.prop(self, "threads")
        if runtime.state["problem"]:
            for line in runtime.state["problem"].split("; "):
                self.layout.label(text=line)
        else:
            self.layout.label(text="using " + str(runtime.state["binary"]))
