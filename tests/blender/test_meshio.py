"""meshio in background Blender: round trips between numpy and mesh datablocks are exact, and
every helper agrees with the same data read element by element."""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import meshio  # noqa: E402


def depsgraph():
    return bpy.context.evaluated_depsgraph_get()


def link(name, mesh):
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def polygons_by_python(mesh):
    return [tuple(mesh.loops[i].vertex_index for i in p.loop_indices) for p in mesh.polygons]


def canonical(triangle):
    """The triangle's corners from its smallest on, its orientation kept."""
    first = int(np.argmin(triangle))
    return tuple(int(triangle[(first + k) % 3]) for k in range(3))


def test_read_triangles_agrees_with_element_access():
    bt.open_sample("spot.blend")
    spot = bpy.data.objects["Spot"]
    mesh = meshio.read_triangles(spot, depsgraph())
    assert mesh.V.dtype == np.float64 and mesh.V.shape == (2930, 3)
    assert mesh.F.dtype == np.int32 and mesh.F.shape == (5856, 3)
    assert np.array_equal(mesh.V, np.array([tuple(v.co) for v in spot.data.vertices], dtype=np.float32))
    spot.data.calc_loop_triangles()
    # In the canonical order: each triangle from its smallest vertex on, sorted.
    listed = sorted((*canonical(t.vertices), t.polygon_index) for t in spot.data.loop_triangles)
    assert np.array_equal(mesh.F, [row[:3] for row in listed])
    assert np.array_equal(mesh.triangle_polygons, [row[3] for row in listed]) and mesh.polygon_count == 5856


def test_triangle_round_trip_is_exact():
    bt.open_sample("spot.blend")
    source = meshio.read_triangles(bpy.data.objects["Spot"], depsgraph())
    copy = link("SpotCopy", meshio.new_mesh("SpotCopy", source.V, source.F))
    back = meshio.read_triangles(copy, depsgraph())
    assert np.array_equal(back.V, source.V) and np.array_equal(back.F, source.F)
    assert len(copy.data.edges) == 3 * 5856 // 2  # closed: every edge in two triangles
    assert not copy.data.validate()  # nothing left to fix


def test_mixed_polygon_round_trip_is_exact():
    bt.open_sample("primitives.blend")
    suzanne = bpy.data.objects["Suzanne"].data
    loop_start, loop_total = meshio.polygon_corners(suzanne)
    corners = np.empty(len(suzanne.loops), dtype=np.int32)
    suzanne.loops.foreach_get("vertex_index", corners)
    V = meshio.vertex_positions(suzanne)
    copy = meshio.new_mesh("SuzanneCopy", V, (corners, loop_total))
    assert polygons_by_python(copy) == polygons_by_python(suzanne)
    assert np.array_equal(meshio.vertex_positions(copy), V)
    assert len(copy.edges) == len(suzanne.edges)
    assert not copy.validate()  # nothing left to fix
    assert set(np.unique(loop_total)) == {3, 4}


def test_quad_array_round_trip():
    bt.open_sample("primitives.blend")
    torus = bpy.data.objects["Torus"].data
    quads = np.array(polygons_by_python(torus))
    copy = meshio.new_mesh("TorusCopy", meshio.vertex_positions(torus), quads)
    assert polygons_by_python(copy) == [tuple(q) for q in quads]


def test_new_mesh_rejects_bad_faces_before_creating_anything():
    V = np.zeros((4, 3))
    meshes = len(bpy.data.meshes)
    nan = V.copy()
    nan[2, 1] = np.nan
    for vertices, faces, message in (
            (V, [[0, 1, 4]], "references vertex 4"), (V, [[0, -1, 2]], "references vertex -1"),
            (V, ([0, 1, 2, 3], [2, 2]), "at least 3"), (V, ([0, 1, 2], [4]), "add up to 4"),
            (V, [[0, 1, 2], [3, 1, 3]], "polygon 1 uses a vertex twice"),
            (V, ([0, 1, 2, 0, 1, 0, 3], [3, 4]), "polygon 1 uses a vertex twice"),
            (nan, [[0, 1, 2]], "vertex 2 has a non-finite coordinate"),
            (V[:, :2], [[0, 1, 2]], "V must have shape (n, 3)"),
            (V, [[0.0, 1.0, 2.0]], "must hold integers")):
        try:
            meshio.new_mesh("Bad", vertices, faces if isinstance(faces, tuple) else np.array(faces))
        except tessa.InputError as error:
            assert message in str(error), (message, str(error))
        else:
            raise AssertionError("accepted %r" % (faces,))
    assert len(bpy.data.meshes) == meshes


def test_large_grid_round_trip_is_exact():
    """A 300 × 300 grid: positions that need all float32 bits, and 178,802 triangles."""
    n = 300
    x, y = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    V = np.stack([x.ravel(), y.ravel(), np.sin(7 * x.ravel()) * np.cos(5 * y.ravel())], axis=1)
    V = V.astype(np.float32).astype(np.float64)
    index = np.arange(n * n).reshape(n, n)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    c, d = index[1:, 1:].ravel(), index[1:, :-1].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]).astype(np.int32)
    grid = link("Grid", meshio.new_mesh("Grid", V, F))
    back = meshio.read_triangles(grid, depsgraph())
    assert np.array_equal(back.V, V) and np.array_equal(back.F, sorted(canonical(t) for t in F))
    assert back.F.dtype == np.int32 and back.triangle_polygons.dtype == np.int32
    assert not grid.data.validate()


def test_polygon_minimum_and_corner_polygons():
    bt.open_sample("primitives.blend")
    suzanne = bpy.data.objects["Suzanne"].data
    F, triangle_polygons = meshio.loop_triangles(suzanne)
    values = np.random.default_rng(1).random(len(F))
    expected = {}
    for value, polygon in zip(values, triangle_polygons):
        expected[polygon] = min(value, expected.get(polygon, np.inf))
    minimum = meshio.polygon_minimum(values, triangle_polygons, len(suzanne.polygons))
    assert np.array_equal(minimum, [expected[p] for p in range(len(suzanne.polygons))])
    assert np.isnan(meshio.polygon_minimum(values[:1], triangle_polygons[:1], 3)[1:]).all()
    corner_polygon = meshio.corner_polygons(suzanne)
    assert all(corner_polygon[i] == p.index for p in suzanne.polygons for i in p.loop_indices)


def test_corner_polygons_with_loops_out_of_polygon_order():
    # Polygon 0 uses corners 3..5 and polygon 1 corners 0..2.
    mesh = bpy.data.meshes.new("Shuffled")
    mesh.vertices.add(4)
    mesh.vertices.foreach_set("co", np.array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0], dtype=np.float32))
    mesh.loops.add(6)
    mesh.loops.foreach_set("vertex_index", np.array([1, 3, 2, 0, 1, 2], dtype=np.int32))
    mesh.polygons.add(2)
    mesh.polygons.foreach_set("loop_start", np.array([3, 0], dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.array([3, 3], dtype=np.int32))
    assert list(meshio.corner_polygons(mesh)) == [1, 1, 1, 0, 0, 0]


def test_attributes_round_trip_in_every_domain_and_type():
    bt.open_sample("primitives.blend")
    mesh = bpy.data.objects["Suzanne"].data
    rng = np.random.default_rng(7)
    sizes = {"POINT": len(mesh.vertices), "EDGE": len(mesh.edges), "FACE": len(mesh.polygons),
             "CORNER": len(mesh.loops)}
    cases = {"FLOAT": lambda n: rng.random(n).astype(np.float32),
             "INT": lambda n: rng.integers(-1000, 1000, n),
             "BOOLEAN": lambda n: rng.random(n) < 0.5,
             "FLOAT_VECTOR": lambda n: rng.random((n, 3)).astype(np.float32),
             "FLOAT2": lambda n: rng.random((n, 2)).astype(np.float32),
             "FLOAT_COLOR": lambda n: rng.random((n, 4)).astype(np.float32)}
    for domain, size in sizes.items():
        for data_type, make in cases.items():
            name = "t_%s_%s" % (domain, data_type)
            values = make(size)
            attribute = meshio.write_attribute(mesh, name, values, domain, data_type)
            assert (attribute.domain, attribute.data_type) == (domain, data_type)
            assert np.array_equal(meshio.read_attribute(mesh, name), values), name
    # Replacing keeps one attribute of that name, with the new type.
    meshio.write_attribute(mesh, "t_POINT_FLOAT", np.arange(sizes["POINT"]), "POINT", "INT")
    assert [a.data_type for a in mesh.attributes if a.name == "t_POINT_FLOAT"] == ["INT"]
    colors = np.tile([[0.0, 0.5, 1.0, 1.0]], (sizes["CORNER"], 1))
    meshio.write_attribute(mesh, "bytes", colors, "CORNER", "BYTE_COLOR")
    assert np.allclose(meshio.read_attribute(mesh, "bytes"), colors, atol=0.005)
    for bad in (lambda: meshio.write_attribute(mesh, "x", np.zeros(3), "POINT", "FLOAT"),
                lambda: meshio.write_attribute(mesh, "x", np.zeros(3), "VOLUME", "FLOAT"),
                lambda: meshio.read_attribute(mesh, "missing")):
        try:
            bad()
        except tessa.InputError:
            pass
        else:
            raise AssertionError("accepted a bad attribute request")


def test_uv_map_round_trip():
    bt.open_sample("spot.blend")
    spot = bpy.data.objects["Spot"].data
    uv = meshio.read_uv_map(spot)
    assert uv.shape == (len(spot.loops), 2)
    assert np.array_equal(uv[[0, 17, 999]], [tuple(spot.uv_layers.active.data[i].uv) for i in (0, 17, 999)])
    meshio.write_uv_map(spot, "Mirrored", 1.0 - uv)
    assert np.array_equal(meshio.read_uv_map(spot, "Mirrored"), (1.0 - uv).astype(np.float32))


def test_sharp_edges_round_trip():
    bt.open_sample("primitives.blend")
    mesh = bpy.data.objects["Torus"].data
    assert len(meshio.sharp_edges(mesh)) == 0
    edges = meshio.edge_vertices(mesh)
    chosen = edges[::7]
    assert meshio.mark_sharp_edges(mesh, chosen[:, ::-1]) == len(chosen)  # either vertex order
    sharp = meshio.sharp_edges(mesh)
    assert np.array_equal(sharp, chosen)
    assert [tuple(e.vertices) for e in mesh.edges if e.use_edge_sharp] == [tuple(p) for p in chosen]
    assert meshio.mark_sharp_edges(mesh, [[0, 300]]) == 0  # not an edge: nothing marked
    assert len(meshio.sharp_edges(mesh)) == 0


def test_vertex_groups_read_in_bulk_on_the_evaluated_mesh():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    n = len(sphere.data.vertices)
    rng = np.random.default_rng(3)
    levels = np.round(rng.random(n), 2)
    members = rng.random(n) < 0.6
    group = sphere.vertex_groups.new(name="Density")
    for level in np.unique(levels[members]):
        group.add(np.flatnonzero(members & (levels == level)).tolist(), float(level), "REPLACE")
    sphere.vertex_groups.new(name="Empty")
    sphere.modifiers.new("Displace", "DISPLACE").strength = 0.3  # keeps the vertices
    objects, meshes, trees = len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.node_groups)

    weights = meshio.vertex_group_weights(bpy.context, sphere, ["Density", "Empty"])
    assert weights.shape == (n, 2)
    expected = np.where(members, levels, 0.0)
    assert np.allclose(weights[:, 0], expected, atol=1e-6), np.abs(weights[:, 0] - expected).max()
    assert not weights[:, 1].any()
    counts = len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.node_groups)
    assert counts == (objects, meshes, trees), "temporary data was left behind"
    try:
        meshio.vertex_group_weights(bpy.context, sphere, ["Nope"])
    except tessa.InputError as error:
        assert "Nope" in str(error)
    else:
        raise AssertionError("a missing vertex group was accepted")


def test_vertex_group_written_in_bulk():
    bt.open_sample("primitives.blend")
    torus = bt.activate("Torus")
    n = len(torus.data.vertices)
    weights = np.linspace(0.0, 1.0, n)
    group = meshio.write_vertex_group(bpy.context, torus, "Ramp", weights)
    assert group.name == "Ramp"
    for i in (1, n // 2, n - 1):
        assert abs(group.weight(i) - weights[i]) < 1e-6
    assert np.allclose(meshio.vertex_group_weights(bpy.context, torus, ["Ramp"])[:, 0], weights, atol=1e-6)
    assert "Ramp" not in torus.data.attributes  # the attribute became the group


bt.run_tests(dict(globals()))
