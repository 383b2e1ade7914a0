"""tessa.remesh_anisotropic in background Blender: topology and counts of the result, quad-dominant
output written as polygons, a planar UV map carried over exactly onto quads, presets, the panel's
button, and errors leaving the scene as it was."""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import meshio, native, properties  # noqa: E402
from tessa.operators import remesh, remesh_anisotropic  # noqa: E402

_tessa = native.module()


def triangles_of(obj):
    mesh = meshio.read_triangles(obj, bpy.context.evaluated_depsgraph_get())
    return mesh.V, mesh.F


def remeshed(name, **options):
    bt.activate(name)
    result = bpy.ops.tessa.remesh_anisotropic(**options)
    assert result == {"FINISHED"}, result
    return bpy.context.view_layer.objects.active


def flat_grid(name, n):
    """A mesh of (n − 1)² quads over [-1, 1]² at z = 0, and its vertex positions."""
    u = np.linspace(-1, 1, n)
    x, y = np.meshgrid(u, u)
    V = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    index = np.arange(n * n).reshape(n, n)
    grid = np.stack([index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]], axis=-1).reshape(-1, 4)
    return V, meshio.new_mesh(name, V, grid)


def polygon_sizes(obj):
    return meshio.polygon_corners(obj.data)[1]


def check_topology(obj, reference, target_vertices):
    report = _tessa.quality_report(*triangles_of(obj))
    assert abs(report["vertices"] - target_vertices) <= 0.05 * target_vertices, report["vertices"]
    assert report["nonmanifold_edges"] == 0
    for key in ("genus", "boundary_loops", "components"):
        assert report[key] == reference[key], (key, report[key], reference[key])
    assert not obj.data.validate(clean_customdata=False), "the result needed Blender's repairs"
    return report


def test_operator_is_registered():
    operator = bpy.types.TESSA_OT_remesh_anisotropic
    assert {"REGISTER", "UNDO"} <= operator.bl_options
    names = {p.identifier for p in bpy.ops.tessa.remesh_anisotropic.get_rna_type().properties}
    assert {"vertices", "edge_length", "anisotropy", "lp", "quads", "quad_angle", "preset", "feature_angle",
            "density_group", "new_object", "use_sharp_edges"} <= names


def test_torus_into_triangles_then_quads():
    bt.open_sample("primitives.blend")
    reference = _tessa.quality_report(*triangles_of(bpy.data.objects["Torus"]))
    result = remeshed("Torus", vertices=1500, new_object=True)
    check_topology(result, reference, 1500)
    assert set(polygon_sizes(result)) == {3}
    stored = properties.report_of(result, "tessa_remesh")
    assert stored["genus"] == reference["genus"] and stored["hausdorff_pct_diag"] < 1.0
    assert "curvature" in [phase.name for phase in result.tessa_remesh.phases]

    quads = remeshed("Torus", vertices=1500, quads=True, quad_angle=40.0, new_object=True)
    check_topology(quads, reference, 1500)
    sizes = polygon_sizes(quads)
    assert set(sizes) <= {3, 4} and (sizes == 4).sum() > 0.3 * len(sizes), np.bincount(sizes)

    # Lp-CVT's square cells pair into more quads.
    lp_quads = remeshed("Torus", vertices=1500, anisotropy=0.0, lp=6, quads=True, quad_angle=40.0, new_object=True)
    check_topology(lp_quads, reference, 1500)
    lp_sizes = polygon_sizes(lp_quads)
    assert set(lp_sizes) <= {3, 4} and (lp_sizes == 4).mean() > (sizes == 4).mean(), np.bincount(lp_sizes)


def test_planar_uv_map_transfers_exactly_onto_quads():
    bt.open_sample("primitives.blend")
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    V, mesh = flat_grid("Plane", 21)
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    meshio.write_uv_map(mesh, "Planar", V[corner_vertex, :2])
    plane = bpy.data.objects.new("Plane", mesh)
    bpy.context.scene.collection.objects.link(plane)
    result = remeshed("Plane", vertices=600, quads=True, quad_angle=40.0)
    assert (polygon_sizes(result) == 4).any()
    corner_vertex = np.empty(len(result.data.loops), dtype=np.int32)
    result.data.loops.foreach_get("vertex_index", corner_vertex)
    uv = meshio.read_uv_map(result.data, "Planar")
    error = np.abs(uv - meshio.vertex_positions(result.data)[corner_vertex, :2]).max()
    assert error < 1e-6, error


def test_fan_triangles_of_mixed_polygons():
    corners = np.array([0, 1, 2, 3, 4, 5, 6, 1, 7, 8, 9, 10])
    F, polygon_of, corner_of_loop = remesh.fan_triangles(corners, [4, 3, 5])
    assert F.tolist() == [[0, 1, 2], [0, 2, 3], [4, 5, 6], [1, 7, 8], [1, 8, 9], [1, 9, 10]]
    assert polygon_of.tolist() == [0, 0, 1, 2, 2, 2]
    assert (F.ravel()[corner_of_loop] == corners).all()


def test_presets_set_the_settings():
    settings = type("Settings", (), {"preset": "MECHANICAL"})()
    remesh_anisotropic._apply_preset(settings, bpy.context)
    for name, value in remesh_anisotropic.PRESETS["MECHANICAL"].items():
        assert getattr(settings, name) == value, name
    # Given to the operator, a preset applies too.
    bt.open_sample("primitives.blend")
    result = remeshed("Torus", vertices=800, preset="QUAD_DOMINANT", quads=False)
    assert (polygon_sizes(result) == 4).any()


def test_quad_dominant_preset_makes_square_quads():
    bt.open_sample("primitives.blend")
    result = remeshed("Torus", vertices=1500, preset="QUAD_DOMINANT", new_object=True)
    mesh = result.data
    V = meshio.vertex_positions(mesh)
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    loop_start, sizes = meshio.polygon_corners(mesh)
    quads = corner_vertex[loop_start[sizes == 4][:, None] + np.arange(4)]
    area = np.empty(len(mesh.polygons))
    mesh.polygons.foreach_get("area", area)
    assert area[sizes == 4].sum() > 0.85 * area.sum()
    previous, here, following = (V[np.roll(quads, shift, axis=1)] for shift in (1, 0, -1))
    u, w = previous - here, following - here
    cosine = (u * w).sum(axis=2) / np.linalg.norm(u, axis=2) / np.linalg.norm(w, axis=2)
    assert np.abs(np.degrees(np.arccos(cosine)) - 90).max() <= 25 + 1e-3


def test_panel_button_runs_with_the_shown_settings():
    bt.open_sample("primitives.blend")
    bt.activate("Icosphere")
    wm = bpy.context.window_manager
    wm.operator_properties_last("tessa.remesh_isotropic").vertices = 1234
    wm.operator_properties_last("tessa.remesh_anisotropic").anisotropy = 0.07
    wm.operator_properties_last("tessa.remesh_anisotropic").lp = 4
    layout = bt.draw_panel(bpy.types.VIEW3D_PT_tessa_remesh)
    buttons = dict(layout.operators)
    button = buttons["tessa.remesh_anisotropic"]
    assert button.vertices == 1234 and abs(button.anisotropy - 0.07) < 1e-6 and button.lp == 4


def test_lp_quads_follow_a_face_attribute():
    bt.open_sample("primitives.blend")
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    _, mesh = flat_grid("Flow", 31)
    flow = mesh.attributes.new("Flow", "FLOAT_VECTOR", "FACE")
    flow.data.foreach_set("vector", np.tile([np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0], len(mesh.polygons)))
    plane = bpy.data.objects.new("Flow", mesh)
    bpy.context.scene.collection.objects.link(plane)
    with bt.operator_error("Anisotropic Remesh", "no vector attribute on its faces named 'Nope'"):
        remeshed("Flow", vertices=600, anisotropy=0.0, lp=6, quads=True, field_attribute="Nope")
    result = remeshed("Flow", vertices=600, anisotropy=0.0, lp=6, quads=True, field_attribute="Flow")
    starts, sizes = meshio.polygon_corners(result.data)
    corner_vertex = np.empty(len(result.data.loops), dtype=np.int32)
    result.data.loops.foreach_get("vertex_index", corner_vertex)
    quads = corner_vertex[starts[sizes == 4][:, None] + np.arange(4)]
    P = meshio.vertex_positions(result.data)
    edges = P[np.roll(quads, -1, axis=1)] - P[quads]
    turn = np.degrees(np.arctan2(edges[..., 1], edges[..., 0])) - 30
    assert len(quads) > 200
    assert np.abs((turn + 45) % 90 - 45).mean() < 12


def test_redo_panel_draws_every_setting():
    bt.open_sample("primitives.blend")
    bt.activate("Icosphere")
    layout = bt.RecordingLayout()
    fake = type("Operator", (), {"layout": layout, "quads": False, "lp": 0})()
    bpy.types.TESSA_OT_remesh_anisotropic.draw(fake, bpy.context)
    drawn = {name for _, name in layout.props}
    names = {p.identifier for p in bpy.ops.tessa.remesh_anisotropic.get_rna_type().properties} - {"rna_type"}
    assert drawn == names, names ^ drawn


def test_errors_leave_the_mesh_untouched():
    bt.open_sample("malformed.blend")
    loose = bt.activate("LooseVertices")
    before = bt.mesh_snapshot(loose.data)
    with bt.operator_error("Anisotropic Remesh", "no faces"):
        bpy.ops.tessa.remesh_anisotropic(vertices=100)
    bt.assert_same_snapshot(before, bt.mesh_snapshot(loose.data))
    bt.open_sample("primitives.blend")
    torus = bt.activate("Torus")
    before = bt.mesh_snapshot(torus.data)
    with bt.operator_error("Anisotropic Remesh", "Lp exponent"):
        bpy.ops.tessa.remesh_anisotropic(vertices=500, lp=3)
    bt.assert_same_snapshot(before, bt.mesh_snapshot(torus.data))


bt.run_tests(dict(globals()))
