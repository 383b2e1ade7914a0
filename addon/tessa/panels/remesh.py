"""The Remesh panel: the main settings of tessa.remesh_isotropic and of tessa.remesh_anisotropic, their
buttons, and the report of the remesh that made the active object's mesh (quality against the input, time per phase, what was
carried over).

The settings shown are each operator's last-used properties (WindowManager.operator_properties_last),
and its button runs with all of them, so that the panel, the redo panel and F3 share one set of
settings.
"""

import textwrap

import bpy

from .. import properties
from .sidebar import SidebarPanel, draw_phases, labelled_row, settings_button

OPERATOR = "tessa.remesh_isotropic"
ANISOTROPIC = "tessa.remesh_anisotropic"
# The anisotropic remesher's own settings; the others are shared with the isotropic one's.
ANISOTROPIC_SETTINGS = ("preset", "anisotropy", "lp", "quads", "quad_angle")


class VIEW3D_PT_tessa_remesh(SidebarPanel, bpy.types.Panel):
    bl_label = "Remesh"
    bl_idname = "VIEW3D_PT_tessa_remesh"

    def draw(self, context):
        layout = self.layout
        obj = self.active_mesh(context)
        if obj is None:
            return
        settings = context.window_manager.operator_properties_last(OPERATOR)
        column = layout.column(align=True)
        column.prop(settings, "vertices")
        column.prop(settings, "edge_length")
        column.prop(settings, "adaptivity")
        column.prop(settings, "feature_angle")
        column = layout.column(align=True)
        column.label(text="Density group:")
        column.prop_search(settings, "density_group", obj, "vertex_groups", text="")
        layout.prop(settings, "new_object")
        settings_button(layout, OPERATOR, settings, "MOD_REMESH")
        anisotropic = context.window_manager.operator_properties_last(ANISOTROPIC)
        column = layout.column(align=True)
        column.prop(anisotropic, "preset", text="")
        column.prop(anisotropic, "anisotropy")
        column.prop(anisotropic, "lp")
        column.prop(anisotropic, "quads")
        button = settings_button(layout, ANISOTROPIC, settings, "MOD_REMESH")
        for name in ANISOTROPIC_SETTINGS:  # the preset first: it sets the others
            setattr(button, name, getattr(anisotropic, name))

        report = properties.report_of(obj, "tessa_remesh")
        if report is None:
            layout.label(text="'%s' was not made by a remesh" % obj.name)
            return
        stored = obj.tessa_remesh
        column = layout.column(align=True)
        for field in properties.REPORT_FIELDS:
            labelled_row(column, field.label, properties.format_value(field, report[field.key]), 0.68)
        labelled_row(column, "Feature vertices", "{:,}".format(stored.feature_vertices), 0.68)
        column.label(text="Hausdorff to '%s'," % stored.reference)
        column.label(text="in % of its diagonal")
        column = layout.column(align=True)
        for line in textwrap.wrap("Carried over: %s" % stored.carried_over, 40):
            column.label(text=line)
        draw_phases(layout, stored, 0.68)
