"""The Packing panel: the collection and main settings of tessa.pack_on_surface and
tessa.pack_in_volume (their last-used properties, as in the redo panel and F3), and their buttons."""

import bpy
from .sidebar import SidebarPanel

OPERATORS = (("tessa.pack_on_surface", "On surface", ("count", "gap", "min_scale", "max_scale", "align"),
              "MOD_TRIANGULATE"),
             ("tessa.pack_in_volume", "In volume", ("count", "gap", "rotate"), "MOD_PHYSICS"))


class VIEW3D_PT_tessa_pack(SidebarPanel, bpy.types.Panel):
    bl_label = "Packing"
    bl_idname = "VIEW3D_PT_tessa_pack"
    select_hint = "Select the base or container mesh"

    def draw(self, context):
        layout = self.layout
        obj = self.active_mesh(context)
        if obj is None:
            return
        window_manager = context.window_manager
        for operator, title, names, icon in OPERATORS:
            settings = window_manager.operator_properties_last(operator)
            box = layout.box()
            box.label(text=title)
            box.prop_search(settings, "collection", bpy.data, "collections")
            column = box.column(align=True)
            for name in names + ("seed",):
                column.prop(settings, name)
            if getattr(settings, "align", None) == "ATTRIBUTE":
                column.prop_search(settings, "direction_attribute", obj.data, "attributes")
            box.operator(operator, icon=icon).collection = settings.collection
