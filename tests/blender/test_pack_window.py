# tessa-test: window
"""tessa.pack_on_surface in Blender's window (under xvfb-run): while it runs, the current layout is
drawn over the viewport (the live preview) without touching the scene; when it ends, the preview
goes and the mosaic is added, or, on Esc, nothing is."""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import preview  # noqa: E402

previews = []  # every preview the operators made, with the number of times each was drawn


class RecordedPreview(preview.InstancePreview):
    def __init__(self, *args):
        super().__init__(*args)
        self.draws = 0
        previews.append(self)

    def _draw(self):
        super()._draw()
        self.draws += self.latest() is not None


preview.InstancePreview = RecordedPreview


def invoke_mosaic(**options):
    bt.activate("Globe")
    with bt.view3d_override():
        return bpy.ops.tessa.pack_on_surface("INVOKE_DEFAULT", collection="Tiles", **options)


def test_setup_scene():
    bpy.ops.mesh.primitive_plane_add(size=0.25)
    tile = bpy.context.active_object
    tile.name = "Tile"
    for owner in tile.users_collection:
        owner.objects.unlink(tile)
    tiles = bpy.data.collections.new("Tiles")
    bpy.context.scene.collection.children.link(tiles)
    tiles.objects.link(tile)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=48, ring_count=24)
    bpy.context.active_object.name = "Globe"
    yield 0.2


def test_preview_is_drawn_while_packing_and_removed_after():
    objects, collections = len(bpy.data.objects), len(bpy.data.collections)
    assert invoke_mosaic(iterations=60) == {"RUNNING_MODAL"}
    shown = previews[-1]
    yield from bt.wait_until(lambda: shown.draws > 0 or not bt.job_threads(), what="the preview to be drawn")
    assert shown.draws > 0, "the job ended before its preview was drawn"
    # The preview draws over the scene; the scene gets nothing until the job ends.
    assert (len(bpy.data.objects), len(bpy.data.collections)) == (objects, collections)
    sources, matrices = shown.latest()
    assert len(sources) > 10 and matrices.shape == (len(sources), 4, 4)
    yield from bt.wait_until(lambda: not bt.job_threads(), timeout=120, what="the packing to end")
    yield from bt.wait_until(lambda: not shown.drawing, what="the preview to be removed")
    assert len(bpy.data.collections) == collections + 1


def test_escape_removes_the_preview_and_adds_nothing():
    collections = len(bpy.data.collections)
    yield from bt.cancel_with_escape(lambda: invoke_mosaic(iterations=60))
    assert not previews[-1].drawing
    assert len(bpy.data.collections) == collections


bt.run_window_tests(globals())
