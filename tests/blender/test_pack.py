"""tessa.pack_in_volume and tessa.pack_on_surface in background Blender: linked duplicates in a new
collection, placed inside the container or on the base, and errors and cancellation leaving the
scene as it was."""

import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import jobs, native  # noqa: E402
from tessa.operators import pack  # noqa: E402


def fresh_scene():
    bpy.ops.wm.read_homefile(use_empty=True)


def collection_of(name, *objects):
    collection = bpy.data.collections.new(name)
    bpy.context.scene.collection.children.link(collection)
    for obj in objects:
        collection.objects.link(obj)
    return collection


def new_object(name, make):
    make()
    obj = bpy.context.active_object
    obj.name = name
    return obj


def world_vertices(obj):
    V = np.array([tuple(v.co) + (1.0,) for v in obj.data.vertices])
    return (V @ np.array(obj.matrix_world).T)[:, :3]


def volume_scene():
    fresh_scene()
    ball = new_object("Ball", lambda: bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=1, radius=1.0))
    bpy.context.scene.collection.objects.unlink(ball)
    collection_of("Balls", ball)
    box = new_object("Box", lambda: bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5, 0, 0)))
    bt.activate("Box")
    return box, ball


def test_pack_in_volume_makes_linked_duplicates_inside():
    box, ball = volume_scene()
    before = set(bpy.data.collections.keys())
    assert bpy.ops.tessa.pack_in_volume(collection="Balls", count=5, iterations=20, seed=2) == {"FINISHED"}
    new = set(bpy.data.collections.keys()) - before
    assert len(new) == 1
    copies = list(bpy.data.collections[new.pop()].objects)
    assert len(copies) == 5
    for copy in copies:
        assert copy.data == ball.data  # linked, not copied
        V = world_vertices(copy)
        assert V[:, 0].min() >= 4 - 1e-5 and V[:, 0].max() <= 6 + 1e-5
        assert np.abs(V[:, 1:]).max() <= 1 + 1e-5


def test_errors_and_cancel_leave_the_scene_alone():
    volume_scene()
    objects, collections = len(bpy.data.objects), len(bpy.data.collections)
    with bt.operator_error("choose the collection"):
        bpy.ops.tessa.pack_in_volume(collection="", count=3)
    bpy.data.collections["Balls"].objects.unlink(bpy.data.objects["Ball"])
    with bt.operator_error("no mesh objects"):
        bpy.ops.tessa.pack_in_volume(collection="Balls", count=3)
    assert (len(bpy.data.objects), len(bpy.data.collections)) == (objects, collections)

    # Cancelled before it starts: compute raises tessa.Cancelled, apply never runs.
    box, ball = volume_scene()
    collections = len(bpy.data.collections)
    original = jobs.JobOperator.new_progress

    def cancelled_progress():
        progress = original()
        progress.cancel()
        return progress

    jobs.JobOperator.new_progress = staticmethod(cancelled_progress)
    try:
        assert bpy.ops.tessa.pack_in_volume(collection="Balls", count=3) == {"CANCELLED"}
    finally:
        jobs.JobOperator.new_progress = staticmethod(original)
    assert len(bpy.data.collections) == collections


def test_pack_on_surface_places_tiles_on_the_sphere():
    fresh_scene()
    tile = new_object("Tile", lambda: bpy.ops.mesh.primitive_plane_add(size=0.3))
    bpy.context.scene.collection.objects.unlink(tile)
    collection_of("Tiles", tile)
    new_object("Globe", lambda: bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=48, ring_count=24))
    bt.activate("Globe")
    before = set(bpy.data.collections.keys())
    assert bpy.ops.tessa.pack_on_surface(collection="Tiles", iterations=10) == {"FINISHED"}
    copies = list(bpy.data.collections[(set(bpy.data.collections.keys()) - before).pop()].objects)
    assert len(copies) > 20
    for copy in copies:
        centre = np.array(copy.matrix_world.translation)
        assert abs(np.linalg.norm(centre) - 1) < 0.02
        normal = np.array(copy.matrix_world.col[2][:3])
        assert normal.dot(centre) / np.linalg.norm(normal) > 0.99


def test_pack_on_surface_does_not_depend_on_the_face_order():
    # The same sphere with its faces listed in reverse order (triangles' corners turned too; a quad's
    # would change its diagonal): Blender may list a primitive's faces in a different order from one
    # session to the next.
    fresh_scene()
    tile = new_object("Tile", lambda: bpy.ops.mesh.primitive_plane_add(size=0.3))
    bpy.context.scene.collection.objects.unlink(tile)
    collection_of("Tiles", tile)
    globe = new_object("Globe", lambda: bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=32, ring_count=16))
    faces = [tuple(p.vertices) for p in globe.data.polygons][::-1]
    data = bpy.data.meshes.new("Reordered")
    data.from_pydata([tuple(v.co) for v in globe.data.vertices], [], [f[1:] + f[:1] if len(f) == 3 else f for f in faces])
    reordered = bpy.data.objects.new("Reordered", data)
    bpy.context.scene.collection.objects.link(reordered)
    layouts = []
    for name in ("Globe", "Reordered"):
        bt.activate(name)
        before = set(bpy.data.collections.keys())
        assert bpy.ops.tessa.pack_on_surface(collection="Tiles", iterations=10) == {"FINISHED"}
        copies = bpy.data.collections[(set(bpy.data.collections.keys()) - before).pop()].objects
        layouts.append(sorted(tuple(np.round(np.array(c.matrix_world), 9).ravel()) for c in copies))
    assert len(layouts[0]) > 10
    assert layouts[0] == layouts[1]


def unit_x_axes(copies):
    X = np.array([tuple(copy.matrix_world.col[0][:3]) for copy in copies])
    return X / np.linalg.norm(X, axis=1)[:, None]


def test_pack_on_surface_aligns_tiles():
    fresh_scene()
    tile = new_object("Tile", lambda: bpy.ops.mesh.primitive_circle_add(vertices=5, radius=0.15, fill_type="NGON"))
    bpy.context.scene.collection.objects.unlink(tile)
    collection_of("Tiles", tile)
    tube = new_object("Tube", lambda: bpy.ops.mesh.primitive_cylinder_add(
        vertices=48, radius=1.0, depth=3.0, end_fill_type="NOTHING"))
    # Rings 0.25 apart along the tube, so that its curvature can be fitted.
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=11)
    bpy.ops.object.mode_set(mode="OBJECT")
    V = np.array([tuple(v.co) for v in tube.data.vertices])
    around = tube.data.attributes.new("Around", "FLOAT_VECTOR", "POINT")
    around.data.foreach_set("vector", np.c_[-V[:, 1], V[:, 0], np.zeros(len(V))].ravel())
    bt.activate("Tube")

    def packed(**options):
        before = set(bpy.data.collections.keys())
        assert bpy.ops.tessa.pack_on_surface(collection="Tiles", iterations=8, **options) == {"FINISHED"}
        copies = list(bpy.data.collections[(set(bpy.data.collections.keys()) - before).pop()].objects)
        assert len(copies) > 20
        return copies

    along = packed(align="CURVATURE")
    assert np.all(np.abs(unit_x_axes(along)[:, 2]) > 0.99)
    copies = packed(align="ATTRIBUTE", direction_attribute="Around")
    centres = np.array([tuple(copy.matrix_world.translation) for copy in copies])
    expected = np.c_[-centres[:, 1], centres[:, 0], np.zeros(len(centres))]
    expected /= np.linalg.norm(expected, axis=1)[:, None]
    assert np.all(np.einsum("ij,ij->i", unit_x_axes(copies), expected) > 0.99)
    with bt.operator_error("no vector attribute on its vertices named 'Missing'"):
        bpy.ops.tessa.pack_on_surface(collection="Tiles", align="ATTRIBUTE", direction_attribute="Missing")


def test_preview_places_the_edges_of_each_copy():
    from tessa import preview
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    world = np.diag([2.0, 2.0, 2.0, 1.0])
    shown = preview.InstancePreview([(V, np.array([[0, 1, 2]]))], world)
    assert shown.latest() is None and not shown.take_change()
    move = np.eye(4)
    move[:3, 3] = (0, 0, 5)
    shown.show({"sources": np.array([0, 0], np.int32), "matrices": np.array([np.eye(4), move])})
    assert shown.take_change() and not shown.take_change()
    points = shown.positions(shown.latest())
    assert points.shape == (12, 3)  # 2 copies × 3 edges × 2 endpoints
    assert {tuple(p) for p in points[:6]} == {(0, 0, 0), (2, 0, 0), (0, 2, 0)}
    assert {tuple(p) for p in points[6:]} == {(0, 0, 10), (2, 0, 10), (0, 2, 10)}


def test_operators_are_registered_with_a_panel():
    assert "UNDO" in bpy.types.TESSA_OT_pack_on_surface.bl_options
    assert "REGISTER" in bpy.types.TESSA_OT_pack_in_volume.bl_options
    assert bpy.types.VIEW3D_PT_tessa_pack.bl_category == "Tessa"
    assert pack.TESSA_OT_pack_in_volume.bl_idname == "tessa.pack_in_volume"


bt.run_tests(globals())
