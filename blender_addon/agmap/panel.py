import bpy

from . import properties, runtime


class AGMAP_PT_panel(bpy.types.Panel):
    bl_label = "agmap"
    bl_idname = "AGMAP_PT_panel"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "agmap"

    def draw(self, context):
        layout = self.layout
        col = layout.column()
        if runtime.state["binary"] is None or runtime.state["problem"]:
            # Blender started from the macOS Dock or the Windows Start menu has no shell PATH: say
            # everywhere the addon looked, so the fix (a path in the preferences) is obvious.
            box = col.box()
            box.label(text="agmap was not found" if runtime.state["binary"] is None else "agmap did not answer",
                      icon="ERROR")
            for place in (runtime.state["looked"] if runtime.state["binary"] is None
                          else [runtime.state["problem"]]):
                box.label(text=place)
            box.label(text="Set its path in Edit > Preferences > Add-ons > agmap")
            box.operator("agmap.refresh", icon="FILE_REFRESH")
            return
        s = context.scene.agmap
        col.prop(s, "metric")
        if s.metric in ("curvature", "curvature-variation"):
            col.prop(s, "strength")
            if s.strength != "DEFAULT":
                col.prop(s, "b" if s.strength == "B" else "anisotropy")
        col.separator()
        col.prop(s, "sources")
        if s.sources == "GROUP" and context.active_object is not None:
            col.prop_search(s, "vertex_group", context.active_object, "vertex_groups")
        if hasattr(s, "source_per_part"):
            col.prop(s, "source_per_part")
        col.prop(s, "apply_modifiers")
        col.separator()
        col.label(text="Outputs")
        col.prop(s, "isocontours")
        col.prop(s, "paths")
        col.prop(s, "offsets")
        row = col.row(align=True)
        row.prop(s, "medial_axis", toggle=True)
        row.prop(s, "ridges", toggle=True)
        row.prop(s, "valleys", toggle=True)
        col.prop(s, "texture")
        if s.texture:
            col.prop(s, "texture_size")
        col.separator()
        meshes = [o for o in context.selected_objects if o.type == "MESH"]
        op = col.operator("agmap.compute", icon="PLAY",
                          text="Compute AG map" + (" (%d objects)" % len(meshes) if len(meshes) > 1 else ""))
        names = properties.setting_names(runtime.state["specs"])
        for name in names:
            setattr(op, name, getattr(s, name))
        wm = context.window_manager
        if wm.agmap_status:
            box = col.box()
            for k, part in enumerate(wm.agmap_status.split("; ")):
                box.label(text=part, icon="ERROR" if part.startswith(("failed", "warning")) else "NONE")
            if wm.agmap_partial and hasattr(s, "source_per_part") and not s.source_per_part:
                box.label(text="Parts without a source stay unreached:")
                again = box.operator("agmap.compute", text="Compute with a source on every part", icon="PLAY")
                for name in names:
                    setattr(again, name, getattr(s, name))
                again.source_per_part = True
        col.separator()
        col.operator("agmap.add_isolines", icon="NODETREE")
