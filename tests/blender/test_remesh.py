"""tessa.remesh_isotropic in background Blender: vertex counts, topology and quality of the result,
UV maps, colors, vertex groups and materials carried over, the density group, a new object or the
mesh replaced, and errors and cancellation leaving the scene as it was."""

import math
import os
import sys

import bmesh
import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import jobs, meshio, native, properties  # noqa: E402
from tessa.operators import remesh  # noqa: E402

_tessa = native.module()


def depsgraph():
    return bpy.context.evaluated_depsgraph_get()


def link(name, mesh, location=(0.0, 0.0, 0.0)):
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj


def triangles_of(obj):
    """(V, F) of obj's own mesh, read back through meshio."""
    mesh = meshio.read_triangles(obj, depsgraph())
    return mesh.V, mesh.F


def remeshed(name, **options):
    """Runs the operator on the object `name`; returns the object that holds the result."""
    bt.activate(name)
    result = bpy.ops.tessa.remesh_isotropic(**options)
    assert result == {"FINISHED"}, result
    return bpy.context.view_layer.objects.active


def check_result(obj, reference, target_vertices, q_mean=0.9):
    """The result's own report (through meshio and _tessa) against the input's topology."""
    V, F = triangles_of(obj)
    report = _tessa.quality_report(V, F)
    assert abs(report["vertices"] - target_vertices) <= 0.02 * target_vertices, report["vertices"]
    assert report["nonmanifold_edges"] == 0
    for key in ("genus", "boundary_loops", "components"):
        assert report[key] == reference[key], (key, report[key], reference[key])
    assert report["q_mean"] >= q_mean, report["q_mean"]
    assert not obj.data.validate(clean_customdata=False), "the result needed Blender's repairs"
    return report


def planar_grid(name, n=20, size=2.0):
    """A flat n × n quad grid over [-size/2, size/2]² in z = 0, with the UV map u = x, v = y."""
    u = np.linspace(-size / 2, size / 2, n + 1)
    x, y = np.meshgrid(u, u)
    V = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    index = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    quads = np.stack([index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]], axis=-1).reshape(-1, 4)
    mesh = meshio.new_mesh(name, V, quads)
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    meshio.write_uv_map(mesh, "Planar", V[corner_vertex, :2])
    return link(name, mesh)


def corner_positions(obj):
    mesh = obj.data
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    return meshio.vertex_positions(mesh)[corner_vertex]


def mean_edge_length_where(obj, select):
    V, F = triangles_of(obj)
    edges = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    middle = (V[edges[:, 0]] + V[edges[:, 1]]) / 2
    lengths = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)
    return lengths[select(middle)].mean()


def empty_scene():
    """A file without objects (read_factory_settings would disable the add-on)."""
    bt.open_sample("primitives.blend")
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)


def scene_state():
    return (sorted(o.name for o in bpy.data.objects), sorted(m.name for m in bpy.data.meshes))


def test_operator_is_registered_with_its_panel():
    assert "REGISTER" in bpy.types.TESSA_OT_remesh_isotropic.bl_options
    assert "UNDO" in bpy.types.TESSA_OT_remesh_isotropic.bl_options
    assert bpy.types.VIEW3D_PT_tessa_remesh.bl_category == "Tessa"
    names = {p.identifier for p in bpy.ops.tessa.remesh_isotropic.get_rna_type().properties}
    assert {"vertices", "edge_length", "lloyd", "lbfgs", "adaptivity", "feature_angle", "seed", "density_group",
            "new_object", "preserve_boundary", "use_sharp_edges"} <= names
    assert remesh.density_of_weights(np.array([0.0, 0.5, 1.0])).tolist() == [1.0, 2.5 ** 4, 256.0]


def test_icosphere_to_a_vertex_count():
    bt.open_sample("primitives.blend")
    reference = _tessa.quality_report(*triangles_of(bpy.data.objects["Icosphere"]))
    result = remeshed("Icosphere", vertices=1000)
    assert result.name == "Icosphere"  # replaced in place by default
    report = check_result(result, reference, 1000, q_mean=0.93)
    stored = properties.report_of(result, "tessa_remesh")
    assert stored["vertices"] == report["vertices"] and stored["genus"] == 0
    assert stored["hausdorff_pct_diag"] is not None and stored["hausdorff_pct_diag"] < 0.5
    assert not result.tessa_quality.valid
    phases = [phase.name for phase in result.tessa_remesh.phases]
    assert phases[0] == "read input" and phases[-1] == "write mesh" and "cvt" in phases and "attributes" in phases


def test_too_few_vertices_for_the_torus_are_raised():
    bt.open_sample("primitives.blend")
    result = remeshed("Torus", vertices=10)
    stored = properties.report_of(result, "tessa_remesh")
    assert stored["genus"] == 1 and stored["components"] == 1
    assert stored["vertices"] > 10


def test_spot_with_its_uv_map_into_a_new_object():
    bt.open_sample("spot.blend")
    spot = bpy.data.objects["Spot"]
    before = bt.mesh_snapshot(spot.data)
    reference = _tessa.quality_report(*triangles_of(spot))
    result = remeshed("Spot", vertices=3000, new_object=True)
    assert result.name == "Spot remeshed" and result is not spot
    assert result.select_get() and not spot.select_get()
    assert np.allclose(np.array(result.matrix_world), np.array(spot.matrix_world))
    check_result(result, reference, 3000, q_mean=0.93)
    bt.assert_same_snapshot(before, bt.mesh_snapshot(spot.data))
    assert [uv.name for uv in result.data.uv_layers] == ["UVMap"]
    uv, original = meshio.read_uv_map(result.data), meshio.read_uv_map(spot.data)
    assert uv.shape == (len(result.data.loops), 2)
    span = np.ptp(uv.reshape(-1, 3, 2), axis=1).max(axis=1)
    original_span = np.ptp(original[meshio.triangle_corners(spot.data)], axis=1).max(axis=1)
    # Triangles as small in UV as the input's (3,000 vertices for 2,930), none across an island's edge.
    # A corner beyond its face's chart extends the chart's facet nearest to it, which gives a span of
    # 0.2 at most here; one across any of the seams that jump by more than 0.35 (121 of the 277 seam
    # vertices) would span more.
    assert np.percentile(span, 99) < 1.2 * np.percentile(original_span, 99)
    assert span.max() < 0.25, span.max()
    assert result.tessa_remesh.reference == "Spot" and result.tessa_remesh.carried_over == "1 UV map"


def test_cad_part_keeps_its_corners_and_creases():
    bt.open_sample("part.blend")
    part = bpy.data.objects["Part"]
    V, F = triangles_of(part)
    reference = _tessa.quality_report(V, F)
    assert reference["genus"] == 2 and reference["q_mean"] < 0.2  # long thin triangles
    result = remeshed("Part", vertices=3000)
    report = check_result(result, reference, 3000)
    W, G = triangles_of(result)
    assert _tessa.quality_report(W, G, reference=(V, F))["hausdorff_pct_diag"] < 0.3
    # The corners of the block are vertices of the result, exactly.
    corners = np.array([[x, y, z] for x in (-1.5, 1.5) for y in (-1.0, 1.0) for z in (-0.4, 0.4) if x > 0 or z < 0])
    distance = np.linalg.norm(W[None, :, :] - corners[:, None, :], axis=2).min(axis=1)
    assert distance.max() < 1e-6, distance
    assert report["min_angle_deg"] > 20


def test_holed_grid_keeps_its_two_boundary_loops():
    bt.open_sample("primitives.blend")
    grid = bpy.data.objects["HoledGrid"]
    reference = _tessa.quality_report(*triangles_of(grid))
    assert reference["boundary_loops"] == 2
    check_result(remeshed("HoledGrid", vertices=600), reference, 600)


def test_planar_uv_map_transfers_exactly():
    empty_scene()
    grid = planar_grid("Plane")
    reference = _tessa.quality_report(*triangles_of(grid))
    result = remeshed("Plane", vertices=800)
    check_result(result, reference, 800)
    uv = meshio.read_uv_map(result.data, "Planar")
    error = np.abs(uv - corner_positions(result)[:, :2]).max()
    assert error < 1e-6, error


def test_suzanne_keeps_her_eyes_apart_and_open():
    # The eyes are parts of their own, set into the head's sockets and touching it at two vertices.
    for vertices in (1000, 2000, 6000):
        empty_scene()
        bpy.ops.mesh.primitive_monkey_add()
        monkey = bpy.context.object
        reference = _tessa.quality_report(*triangles_of(monkey))
        assert (reference["components"], reference["boundary_loops"]) == (3, 4), reference
        report = _tessa.quality_report(*triangles_of(remeshed(monkey.name, vertices=vertices)))
        for key in ("genus", "boundary_loops", "components", "nonmanifold_edges"):
            assert report[key] == reference[key], (vertices, key, report[key], reference[key])


def test_uv_sphere_seam_is_not_bridged():
    empty_scene()
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16)
    sphere = bpy.context.object
    original_span = np.ptp(meshio.read_uv_map(sphere.data)[meshio.triangle_corners(sphere.data), 0], axis=1)
    result = remeshed(sphere.name, vertices=1500)
    uv = meshio.read_uv_map(result.data)
    span = np.ptp(uv[:, 0].reshape(-1, 3), axis=1)  # u range of each new triangle
    assert span.max() < 0.25, span.max()  # a triangle across the seam would span u from 0 to 1
    assert np.median(span) < 2 * np.median(original_span)


def test_result_does_not_depend_on_the_face_order():
    # The same UV sphere with its faces listed in reverse order and its triangles' corners turned
    # (a quad's would change its diagonal), UV map included: Blender may list a primitive's faces
    # in a different order from one session to the next.
    empty_scene()
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16)
    sphere = bpy.context.object
    uv = meshio.read_uv_map(sphere.data)
    faces, face_uvs = [], []
    for polygon in reversed(sphere.data.polygons):
        turn = 1 if polygon.loop_total == 3 else 0
        loops = list(polygon.loop_indices)
        loops = loops[turn:] + loops[:turn]
        faces.append([sphere.data.loops[i].vertex_index for i in loops])
        face_uvs.append(uv[loops])
    data = bpy.data.meshes.new("Reordered")
    data.from_pydata([tuple(v.co) for v in sphere.data.vertices], [], faces)
    data.uv_layers.new(name="UVMap").data.foreach_set("uv", np.concatenate(face_uvs).astype(np.float32).ravel())
    reordered = link("Reordered", data)
    results = [remeshed(obj.name, vertices=600, seed=3, new_object=True) for obj in (sphere, reordered)]
    positions = [meshio.vertex_positions(obj.data) for obj in results]
    assert len(positions[0]) > 500
    assert np.array_equal(positions[0], positions[1])
    assert np.array_equal(meshio.read_uv_map(results[0].data), meshio.read_uv_map(results[1].data))


def test_vertex_groups_and_point_colors_of_linear_functions_transfer_exactly():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    V = meshio.vertex_positions(sphere.data)
    meshio.write_vertex_group(bpy.context, sphere, "Ramp", 0.5 + 0.4 * V[:, 0])
    meshio.write_vertex_group(bpy.context, sphere, "Slope", 0.5 - 0.3 * V[:, 2])
    sphere.vertex_groups["Slope"].lock_weight = True
    sphere.vertex_groups.active_index = 0
    colors = np.concatenate([0.5 + 0.5 * V, np.ones((len(V), 1))], axis=1)
    meshio.write_attribute(sphere.data, "Tint", colors, "POINT", "FLOAT_COLOR")
    meshio.write_attribute(sphere.data, "Height", V[:, 2] * 2.0, "POINT", "FLOAT")
    # On the input surface (fit off), the values of linear functions are those at the new vertices.
    result = remeshed("Icosphere", vertices=900, fit=False)
    assert [(g.name, g.lock_weight) for g in result.vertex_groups] == [("Ramp", False), ("Slope", True)]
    assert result.vertex_groups.active_index == 0
    W = meshio.vertex_positions(result.data)
    weights = meshio.vertex_group_weights(bpy.context, result, ["Ramp", "Slope"])
    assert np.abs(weights[:, 0] - (0.5 + 0.4 * W[:, 0])).max() < 1e-5
    assert np.abs(weights[:, 1] - (0.5 - 0.3 * W[:, 2])).max() < 1e-5
    tint = meshio.read_attribute(result.data, "Tint")
    assert result.data.attributes["Tint"].domain == "POINT"
    assert np.abs(tint[:, :3] - (0.5 + 0.5 * W)).max() < 1e-5 and np.allclose(tint[:, 3], 1.0)
    assert np.abs(meshio.read_attribute(result.data, "Height") - 2.0 * W[:, 2]).max() < 1e-5
    assert result.tessa_remesh.carried_over == "1 UV map, 1 color attribute, 1 attribute, 2 vertex groups"


def test_corner_colors_keep_their_face_values():
    # Each face of a cube has its own corner color: every new triangle lies on one face and has its color.
    empty_scene()
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.object
    face_colors = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 0, 1], [0, 1, 1, 1], [1, 0, 1, 1]], float)
    meshio.write_attribute(cube.data, "Faces", face_colors[meshio.corner_polygons(cube.data)], "CORNER", "FLOAT_COLOR")
    cube.data.color_attributes.active_color_name = "Faces"
    result = remeshed(cube.name, vertices=1200)
    assert result.data.color_attributes.active_color_name == "Faces"
    colors = meshio.read_attribute(result.data, "Faces").reshape(-1, 3, 4)
    assert np.abs(colors - colors[:, :1]).max() < 1e-5  # no triangle blends two faces
    found = {tuple(np.round(c)) for c in colors[:, 0]}
    assert found == {tuple(c) for c in face_colors}, found


def test_density_group_makes_smaller_triangles_where_painted():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    V = meshio.vertex_positions(sphere.data)
    meshio.write_vertex_group(bpy.context, sphere, "Detail", (V[:, 0] > 0).astype(float))
    result = remeshed("Icosphere", vertices=2000, density_group="Detail")
    fine = mean_edge_length_where(result, lambda p: p[:, 0] > 0.3)
    coarse = mean_edge_length_where(result, lambda p: p[:, 0] < -0.3)
    assert fine < 0.4 * coarse, (fine, coarse)  # 1/4 where painted, minus the transition
    with bt.operator_error("no vertex group named 'Nope'"):
        bpy.ops.tessa.remesh_isotropic(vertices=500, density_group="Nope")


def test_edge_length_instead_of_a_count():
    bt.open_sample("primitives.blend")
    result = remeshed("Icosphere", edge_length=0.1)
    length = mean_edge_length_where(result, lambda p: np.ones(len(p), bool))
    assert 0.08 < length < 0.12, length


def test_replace_keeps_modifiers_transform_and_materials():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    sphere.location = (1.0, 2.0, 3.0)
    sphere.rotation_euler = (0.3, 0.2, 0.1)
    sphere.modifiers.new("Subdivision", "SUBSURF").levels = 1
    sphere.modifiers.new("Displace", "DISPLACE").strength = 0.1
    red, blue = bpy.data.materials.new("Red"), bpy.data.materials.new("Blue")
    sphere.data.materials.append(red)
    sphere.data.materials.append(blue)
    centres = np.array([p.center[0] for p in sphere.data.polygons])
    meshio.write_polygon_values(sphere.data, "material_index", (centres > 0).astype(np.int32))
    sphere.material_slots[1].link = "OBJECT"
    sphere.material_slots[1].material = blue
    bpy.context.view_layer.update()
    matrix = np.array(sphere.matrix_world)
    old_mesh_name = sphere.data.name
    objects = len(bpy.data.objects)

    result = remeshed("Icosphere", vertices=800)
    assert result is sphere and len(bpy.data.objects) == objects
    assert sphere.data.name == old_mesh_name and len(sphere.data.vertices) != 642
    assert [(m.name, m.type) for m in sphere.modifiers] == [("Subdivision", "SUBSURF"), ("Displace", "DISPLACE")]
    assert np.allclose(np.array(sphere.matrix_world), matrix)
    assert [(s.link, s.material.name) for s in sphere.material_slots] == [("DATA", "Red"), ("OBJECT", "Blue")]
    # The modifiers' input is the object's own mesh: the result has the requested count.
    assert abs(len(sphere.data.vertices) - 800) <= 16
    index = meshio.polygon_values(sphere.data, "material_index")
    new_centres = np.array([p.center[0] for p in sphere.data.polygons])
    assert (index[new_centres > 0.1] == 1).all() and (index[new_centres < -0.1] == 0).all()
    assert set(np.unique(index)) == {0, 1}


def test_smooth_shading_and_sharp_edges():
    empty_scene()
    bpy.ops.mesh.primitive_cylinder_add(vertices=48)
    cylinder = bpy.context.object
    # The cap rims bend by 90°; with the feature angle at 180 only the edges marked sharp stay.
    edges = meshio.edge_vertices(cylinder.data)
    z = meshio.vertex_positions(cylinder.data)[:, 2]
    meshio.mark_sharp_edges(cylinder.data, edges[z[edges[:, 0]] == z[edges[:, 1]]])
    meshio.write_polygon_values(cylinder.data, "use_smooth", np.ones(len(cylinder.data.polygons), bool))
    result = remeshed(cylinder.name, vertices=1500, feature_angle=180.0, use_sharp_edges=True)
    assert meshio.polygon_values(result.data, "use_smooth").all()
    assert result.tessa_remesh.feature_vertices > 0
    V, _ = triangles_of(result)
    on_rims = np.abs(np.abs(V[:, 2]) - 1.0) < 1e-3  # the fit moves them across the rim, by 1e-4 here
    on_circle = np.abs(np.linalg.norm(V[:, :2], axis=1) - 1.0) < 1e-2
    assert np.count_nonzero(on_rims & on_circle) >= 2 * 40  # both rims kept as vertex lines


def test_errors_leave_the_mesh_untouched():
    bt.open_sample("malformed.blend")
    loose = bt.activate("LooseVertices")
    before = bt.mesh_snapshot(loose.data)
    state = scene_state()
    with bt.operator_error("Isotropic Remesh", "no faces"):
        bpy.ops.tessa.remesh_isotropic(vertices=100)
    bt.assert_same_snapshot(before, bt.mesh_snapshot(loose.data))
    assert scene_state() == state and not loose.tessa_remesh.valid

    # Three triangles on one edge.
    book = bmesh.new()
    a, b = book.verts.new((0, 0, 0)), book.verts.new((0, 0, 1))
    for angle in (0.0, 2.0, 4.0):
        book.faces.new((a, b, book.verts.new((math.cos(angle), math.sin(angle), 0.5))))
    mesh = bpy.data.meshes.new("Book")
    book.to_mesh(mesh)
    link("Book", mesh)
    bt.activate("Book")
    before, state = bt.mesh_snapshot(mesh), scene_state()
    with bt.operator_error("non-manifold"):
        bpy.ops.tessa.remesh_isotropic(vertices=100, new_object=True)
    bt.assert_same_snapshot(before, bt.mesh_snapshot(mesh))
    assert scene_state() == state


def test_cancelled_progress_leaves_the_scene_unchanged():
    bt.open_sample("primitives.blend")
    torus = bt.activate("Torus")
    before = bt.mesh_snapshot(torus.data)
    state = scene_state()
    original = jobs.JobOperator.__dict__["new_progress"]

    def cancelled_progress():
        progress = _tessa.Progress()
        progress.cancel()
        return progress

    for new_object in (False, True):
        jobs.JobOperator.new_progress = staticmethod(cancelled_progress)
        try:
            assert bpy.ops.tessa.remesh_isotropic(vertices=500, new_object=new_object) == {"CANCELLED"}
        finally:
            jobs.JobOperator.new_progress = original
        bt.assert_same_snapshot(before, bt.mesh_snapshot(torus.data))
        assert scene_state() == state and not torus.tessa_remesh.valid


def test_cancel_during_the_attribute_transfer():
    """Cancelled after the remesh, while the attributes move: still nothing changes."""
    bt.open_sample("spot.blend")
    spot = bt.activate("Spot")
    before, state = bt.mesh_snapshot(spot.data), scene_state()
    progresses, transfers = [], []
    original_progress = jobs.JobOperator.__dict__["new_progress"]
    original_transfer = _tessa.transfer_attributes

    def recorded_progress():
        progresses.append(_tessa.Progress())
        return progresses[-1]

    def transfer_cancelled_by_the_user(*args, **kwargs):
        transfers.append(kwargs)
        progresses[-1].cancel()  # Esc while the first transfer runs
        return original_transfer(*args, **kwargs)

    jobs.JobOperator.new_progress = staticmethod(recorded_progress)
    _tessa.transfer_attributes = transfer_cancelled_by_the_user
    try:
        assert bpy.ops.tessa.remesh_isotropic(vertices=500) == {"CANCELLED"}
    finally:
        jobs.JobOperator.new_progress = original_progress
        _tessa.transfer_attributes = original_transfer
    assert len(transfers) == 1, "the transfers went on after the cancel"
    bt.assert_same_snapshot(before, bt.mesh_snapshot(spot.data))
    assert scene_state() == state


def test_panel_shows_the_settings_and_the_report():
    bt.open_sample("primitives.blend")
    panel = bpy.types.VIEW3D_PT_tessa_remesh
    bt.activate("Torus")
    layout = bt.draw_panel(panel)
    assert ("'Torus' was not made by a remesh", "NONE") in layout.labels
    assert [idname for idname, _ in layout.operators] == ["tessa.remesh_isotropic", "tessa.remesh_anisotropic"]
    shown = [name for _, name in layout.props]
    assert shown == ["vertices", "edge_length", "adaptivity", "feature_angle", "density_group", "new_object",
                     "preset", "anisotropy", "lp", "quads"]
    # The button runs with the settings shown: the operator's last-used properties.
    settings = bpy.context.window_manager.operator_properties_last("tessa.remesh_isotropic")
    settings.vertices, settings.lbfgs = 1234, 17
    button = bt.draw_panel(panel).operators[0][1]
    assert (button.vertices, button.lbfgs, button.new_object) == (1234, 17, settings.new_object)

    result = remeshed("Torus", vertices=700)
    report = properties.report_of(result, "tessa_remesh")
    texts = [text for text, _ in bt.draw_panel(panel).labels]
    for field in properties.REPORT_FIELDS:
        assert texts[texts.index(field.label) + 1] == properties.format_value(field, report[field.key]), field.key
    assert texts[texts.index("Genus") + 1] == "1"
    assert "Hausdorff to 'Torus (before)'," in texts
    assert "Carried over: 1 UV map" in texts
    phases = result.tessa_remesh.phases
    assert texts[texts.index("total") + 1] == "%.2f" % sum(p.seconds for p in phases)
    for phase in phases:
        assert texts[texts.index(phase.name) + 1] == "%.2f" % phase.seconds


def test_redo_panel_draws_every_setting():
    bt.open_sample("primitives.blend")
    bt.activate("Icosphere")
    layout = bt.RecordingLayout()
    fake = type("Operator", (), {"layout": layout})()
    bpy.types.TESSA_OT_remesh_isotropic.draw(fake, bpy.context)
    drawn = {name for _, name in layout.props}
    names = {p.identifier for p in bpy.ops.tessa.remesh_isotropic.get_rna_type().properties} - {"rna_type"}
    assert drawn == names, names ^ drawn


def test_needs_a_mesh_in_object_mode():
    bt.open_sample("primitives.blend")
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.tessa.remesh_isotropic.poll()
    bt.activate("Torus")
    assert bpy.ops.tessa.remesh_isotropic.poll()


bt.run_tests(dict(globals()))
