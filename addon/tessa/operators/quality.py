"""tessa.quality_report: the quality report of the active mesh, shown in the sidebar and as colors.

The report is _tessa.quality_report of the evaluated mesh (modifiers applied), triangulated as
Blender draws it, in object space. Besides keeping the report on the object for the panel, it writes
two attributes on the object's mesh when the modifiers keep its faces:

- ``tessa_quality``: a face-corner byte color, red (Q = 0) → yellow (Q = 0.5) → green (Q = 1),
  each polygon colored by its worst triangle, made the active color attribute. Seen in the viewport
  with Viewport Shading > Solid > Color: Attribute. (Corners, because Blender draws only point and
  corner color attributes; every corner of a polygon has the polygon's color.)
- ``tessa_quality_q``: the same worst Q per polygon, as a float face attribute for the
  spreadsheet, Geometry Nodes and scripts.
"""

import dataclasses

import bpy
import numpy as np

from .. import jobs, meshio, native, properties

COLOR_ATTRIBUTE = "tessa_quality"
Q_ATTRIBUTE = "tessa_quality_q"


@dataclasses.dataclass
class QualityInputs:
    object_name: str
    mesh: meshio.TriangleMesh
    reference: tuple  # (V, F) in the object's space, or None
    reference_name: str
    hausdorff_tolerance: float


def quality_colors(Q):
    """(len(Q), 4) linear RGBA: red at Q = 0, yellow at 0.5, green at 1, evenly in sRGB; NaN → grey."""
    Q = np.clip(np.nan_to_num(np.asarray(Q, dtype=np.float64), nan=-1.0), -1.0, 1.0)
    srgb = np.zeros((len(Q), 4))
    srgb[:, 0] = np.clip(2.0 * (1.0 - Q), 0.0, 1.0)
    srgb[:, 1] = np.clip(2.0 * Q, 0.0, 1.0)
    srgb[Q < 0, :3] = 0.5
    srgb[:, 3] = 1.0
    rgb = srgb[:, :3]
    srgb[:, :3] = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    return srgb


def _object_space(V, from_matrix, to_matrix):
    """V given in the space of from_matrix, expressed in the space of to_matrix (world matrices)."""
    M = np.array(to_matrix.inverted_safe() @ from_matrix)
    return V @ M[:3, :3].T + M[:3, 3]


class TESSA_OT_quality_report(jobs.JobOperator, bpy.types.Operator):
    """Measure triangle quality, angles, topology and (with a reference) the Hausdorff distance of \
the active mesh, and color its faces by quality"""

    bl_idname = "tessa.quality_report"
    bl_label = "Quality Report"
    bl_options = {"REGISTER", "UNDO"}
    job_label = "Tessa quality report"

    reference: bpy.props.StringProperty(
        name="Reference",
        description="Mesh object to measure the two-sided Hausdorff distance to, in % of its bounding-box "
                    "diagonal; empty to skip the distance")
    hausdorff_tolerance: bpy.props.FloatProperty(
        name="Hausdorff Tolerance", min=1e-9, max=0.1, default=1e-4, precision=6, step=0.001,
        description="How far below the true Hausdorff distance the reported one may be, as a fraction "
                    "of the reference's bounding-box diagonal (0.0001: the % is at most 0.01 below the truth)")
    color_faces: bpy.props.BoolProperty(
        name="Color Faces", default=True,
        description="Write the tessa_quality color attribute (red: bad, green: equilateral) and the "
                    "tessa_quality_q face attribute")

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "reference", bpy.data, "objects")
        layout.prop(self, "hausdorff_tolerance")
        layout.prop(self, "color_faces")

    def gather(self, context):
        obj = context.active_object
        if obj.library is not None:
            raise native.InputError("'%s' is linked from a library; make it local first" % obj.name)
        depsgraph = context.evaluated_depsgraph_get()
        mesh = meshio.read_triangles(obj, depsgraph)
        reference = None
        if self.reference:
            source = bpy.data.objects.get(self.reference)
            if source is None or source.type != "MESH":
                raise native.InputError("the reference '%s' is not a mesh object of this file"
                                        % self.reference)
            ref = meshio.read_triangles(source, depsgraph)
            reference = (_object_space(ref.V, source.matrix_world, obj.matrix_world), ref.F)
        return QualityInputs(obj.name, mesh, reference, self.reference, self.hausdorff_tolerance)

    @staticmethod
    def compute(inputs, progress):
        tessa = native.module()
        mesh = inputs.mesh
        report = tessa.quality_report(mesh.V, mesh.F, reference=inputs.reference, progress=progress,
                                      hausdorff_tolerance=inputs.hausdorff_tolerance)
        return report, tessa.face_quality(mesh.V, mesh.F)

    def apply(self, context, inputs, result):
        report, triangle_q = result
        obj = bpy.data.objects[inputs.object_name]
        data = obj.data
        not_colored = None
        if data.library is not None:
            not_colored = "its mesh is linked from a library"
        elif inputs.mesh.polygon_count != len(data.polygons) or len(inputs.mesh.V) != len(data.vertices):
            not_colored = "its modifiers change its faces; apply them to see the colors"
        properties.store_report(obj, report, inputs.reference_name)
        if self.color_faces and not_colored:
            self.report({"WARNING"}, "The faces of '%s' were not colored: %s" % (obj.name, not_colored))
        elif self.color_faces:
            polygon_q = meshio.polygon_minimum(triangle_q, inputs.mesh.triangle_polygons, len(data.polygons))
            meshio.write_attribute(data, Q_ATTRIBUTE, polygon_q, "FACE", "FLOAT")
            corner_colors = quality_colors(polygon_q)[meshio.corner_polygons(data)]
            meshio.write_attribute(data, COLOR_ATTRIBUTE, corner_colors, "CORNER", "BYTE_COLOR")
            data.color_attributes.active_color_name = COLOR_ATTRIBUTE
        genus = report["genus"]
        self.report({"INFO"}, "'%s': Q mean %.3f, Q min %.3f, min angle %.1f°, genus %s"
                    % (obj.name, report["q_mean"], report["q_min"], report["min_angle_deg"],
                       "undefined" if genus is None else genus))
