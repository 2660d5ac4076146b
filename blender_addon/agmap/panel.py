import bpy

from .properties import SETTING_NAMES


class AGMAP_PT_panel(bpy.types.Panel):
    bl_label = "agmap"
    bl_idname = "AGMAP_PT_panel"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "agmap"

    def draw(self, context):
        layout = self.layout
        s = context.scene.agmap
        col = layout.column()
        col.prop(s, "metric")
        if s.metric != "euclidean":
            col.prop(s, "use_b")
            col.prop(s, "b" if s.use_b else "anisotropy")
        col.separator()
        col.prop(s, "sources")
        if s.sources == "GROUP" and context.active_object is not None:
            col.prop_search(s, "vertex_group", context.active_object, "vertex_groups")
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
        op = col.operator("agmap.compute", icon="PLAY")
        for name in SETTING_NAMES:
            setattr(op, name, getattr(s, name))
        status = context.window_manager.agmap_status
        if status:
            col.label(text=status)
