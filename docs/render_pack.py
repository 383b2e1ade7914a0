"""Packs two scenes with Tessa and renders them side by side, for the README and scripts/demo.sh:
a tile mosaic on a sphere (tessa.pack_on_surface with four random convex tiles) and mixed objects
packed in a cube (tessa.pack_in_volume: 48 balls, tori and ellipsoids at their largest common scale):

    blender -b --factory-startup --python-exit-code 1 --python docs/render_pack.py -- ADDON.zip [OUTPUT_DIR]

The add-on is installed from ADDON.zip and enabled, as a user would; BLENDER_USER_SCRIPTS must name
a scratch folder for that (scripts/demo.sh makes one). OUTPUT_DIR defaults to docs/images; the
picture is pack.png.
"""

import math
import pathlib
import sys
import time

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from rendering import install_addon, SURFACE, WIRE, camera_axes, frame, label, material, render, world_points  # noqa: E402

OUTPUT_DIR = install_addon("render_pack.py")

COLORS = ((0.85, 0.42, 0.25, 1), (0.95, 0.75, 0.30, 1), (0.30, 0.60, 0.75, 1), (0.45, 0.70, 0.40, 1))
VIEW = (0.2, -1.0, 0.45)


def mesh_object(name, vertices, faces, color):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in vertices], [], [tuple(f) for f in faces])  # a few dozen vertices
    mesh.materials.append(material(name, color))
    return bpy.data.objects.new(name, mesh)


def convex_tile(name, rng, radius, thickness, color):
    """A random convex polygon in the XY plane (seven corners on a circle), as a thin prism."""
    angles = np.sort(rng.uniform(0, 2 * math.pi, 7))
    outline = np.c_[radius * np.cos(angles), radius * np.sin(angles)]
    n = len(outline)
    vertices = [(x, y, 0.0) for x, y in outline] + [(x, y, thickness) for x, y in outline]
    faces = [tuple(range(n))[::-1], tuple(range(n, 2 * n))] + [(k, (k + 1) % n, n + (k + 1) % n, n + k) for k in range(n)]
    return mesh_object(name, vertices, faces, color)


def collection_of(name, objects):
    collection = bpy.data.collections.new(name)
    bpy.context.scene.collection.children.link(collection)
    for obj in objects:
        collection.objects.link(obj)
    collection.hide_render = True  # the sources; their packed copies are shown
    return collection


def activate(obj):
    for other in bpy.context.view_layer.objects:
        other.select_set(other is obj)
    bpy.context.view_layer.objects.active = obj


def packed_copies(before):
    return [obj for name in set(bpy.data.collections.keys()) - before for obj in bpy.data.collections[name].objects]


def mosaic(location):
    rng = np.random.default_rng(3)
    tiles = [convex_tile("Tile %d" % k, rng, 0.16, 0.03, COLORS[k]) for k in range(4)]
    collection_of("Tiles", tiles)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=96, ring_count=48, location=location)
    globe = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    globe.data.materials.append(material("Globe", SURFACE))
    activate(globe)
    before = set(bpy.data.collections.keys())
    start = time.perf_counter()
    if bpy.ops.tessa.pack_on_surface(collection="Tiles", gap=0.01, iterations=40) != {"FINISHED"}:
        sys.exit("tessa.pack_on_surface did not finish")
    copies = packed_copies(before)
    print("mosaic: %d tiles in %.1f s" % (len(copies), time.perf_counter() - start))
    return globe, copies


def packing(location):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2, radius=0.22)
    ball = bpy.context.active_object
    bpy.ops.mesh.primitive_torus_add(major_radius=0.2, minor_radius=0.08)
    torus = bpy.context.active_object
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2, radius=0.2)
    ellipsoid = bpy.context.active_object
    ellipsoid.data.transform(np.diag([1.5, 0.8, 0.8, 1.0]))
    sources = (ball, torus, ellipsoid)
    for obj, color in zip(sources, COLORS[1:]):
        bpy.context.scene.collection.objects.unlink(obj)
        bpy.ops.object.select_all(action="DESELECT")
        obj.data.materials.append(material(obj.name, color))
        obj.data.polygons.foreach_set("use_smooth", [True] * len(obj.data.polygons))
    collection_of("Parts", sources)
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=location)
    box = bpy.context.active_object
    activate(box)
    before = set(bpy.data.collections.keys())
    start = time.perf_counter()
    if bpy.ops.tessa.pack_in_volume(collection="Parts", count=48, iterations=100) != {"FINISHED"}:
        sys.exit("tessa.pack_in_volume did not finish")
    copies = packed_copies(before)
    print("packing: %d objects in %.1f s" % (len(copies), time.perf_counter() - start))
    # The container as its edges only, so that what is inside shows.
    modifier = box.modifiers.new("Wireframe", "WIREFRAME")
    modifier.thickness = 0.02
    box.data.materials.append(material("Box", WIRE))
    return box, copies


def main():
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    rotation, right, up = camera_axes(VIEW)
    globe, tiles = mosaic(Vector((0, 0, 0)))
    box, parts = packing(Vector(right * 2.6))
    bpy.context.view_layer.update()
    camera = frame(scene, [globe, box], VIEW)
    bottom = min((world_points(obj) @ up).min() for obj in (globe, box)) - 0.25  # one line for both labels
    for obj, text in ((globe, "%d tiles on a sphere (pack_on_surface)" % len(tiles)),
                      (box, "%d objects in a cube (pack_in_volume)" % len(parts))):
        center = world_points(obj).mean(axis=0)
        label(text, Vector(center + up * (bottom - center @ up)), rotation, 0.024 * camera.data.ortho_scale)
    render(scene, OUTPUT_DIR / "pack.png")


main()
