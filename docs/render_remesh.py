"""Remeshes the shipped samples with Tessa, prints the reports, and renders each before (left) and
after (right) with its wireframe over the shading, for the README and scripts/demo.sh:

    blender -b --factory-startup --python-exit-code 1 --python docs/render_remesh.py -- ADDON.zip [OUTPUT_DIR]

The add-on is installed from ADDON.zip and enabled, as a user would; BLENDER_USER_SCRIPTS must name
a scratch folder for that (scripts/demo.sh makes one), so that the user's Blender is left as it was.
OUTPUT_DIR defaults to docs/images: remesh_spot.png (Spot, Keenan Crane's cow, to 5,000 vertices),
remesh_part.png (a machined block, to 4,000 vertices: its creases stay crisp) and
remesh_spot_quads.png (Spot with the Quad-dominant preset of tessa.remesh_anisotropic: Lp-CVT).
Workbench renders them headless; the wireframe is a Wireframe modifier on a copy of each object.
"""

import dataclasses
import pathlib
import sys
import time

import bpy
import numpy as np
from mathutils import Vector

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from rendering import install_addon, REPO, camera_axes, frame, label, render, show_with_wireframe, world_points  # noqa: E402

OUTPUT_DIR = install_addon("render_remesh.py")
from tessa import meshio, native, properties  # noqa: E402  (importable once installed)

@dataclasses.dataclass
class Demo:
    sample: str
    object_name: str
    vertices: int
    image: str
    view: tuple  # direction from the objects to the camera
    operator: str = "remesh_isotropic"
    options: dict = dataclasses.field(default_factory=dict)
    title: str = "Tessa remesh"


DEMOS = (
    Demo("spot.blend", "Spot", 5000, "remesh_spot.png", (-0.45, 1.0, 0.4)),
    Demo("part.blend", "Part", 4000, "remesh_part.png", (0.35, -1.0, 0.9)),
    Demo("spot.blend", "Spot", 3000, "remesh_spot_quads.png", (-0.45, 1.0, 0.4), "remesh_anisotropic",
         dict(preset="QUAD_DOMINANT"), "Tessa quad-dominant (Lp-CVT)"),
)


def mean_edge_length(obj):
    F, _ = meshio.loop_triangles(obj.data)
    V = meshio.vertex_positions(obj.data)
    return float(np.linalg.norm(V[F] - V[np.roll(F, 1, axis=1)], axis=2).mean())


def print_report(obj, seconds):
    report = properties.report_of(obj, "tessa_remesh")
    stored = obj.tessa_remesh
    print("\nTessa remesh of '%s' (%.1f s):" % (stored.reference, seconds))
    for field in properties.REPORT_FIELDS:
        print("  %-24s %s" % (field.label, properties.format_value(field, report[field.key])))
    print("  %-24s %s" % ("Feature vertices", format(stored.feature_vertices, ",")))
    print("  %-24s %s" % ("Carried over", stored.carried_over))
    print("  seconds per phase: " + ", ".join("%s %.2f" % (p.name, p.seconds) for p in stored.phases))


def run(demo):
    bpy.ops.wm.open_mainfile(filepath=str(REPO / "blend_samples" / demo.sample), load_ui=False)
    scene = bpy.context.scene
    source = bpy.data.objects[demo.object_name]
    for other in bpy.context.view_layer.objects:
        other.select_set(other is source)
    bpy.context.view_layer.objects.active = source
    V, F = meshio.vertex_positions(source.data), meshio.loop_triangles(source.data)[0]
    before = native.module().quality_report(V, F)

    start = time.perf_counter()
    operator = getattr(bpy.ops.tessa, demo.operator)
    if operator(vertices=demo.vertices, new_object=True, **demo.options) != {"FINISHED"}:
        sys.exit("tessa.%s did not finish on %s" % (demo.operator, demo.object_name))
    result = bpy.context.view_layer.objects.active
    print_report(result, time.perf_counter() - start)
    after = properties.report_of(result, "tessa_remesh")

    # Side by side: the result to the right of the input, as the camera sees it, labels below.
    rotation, right, up = camera_axes(demo.view)
    extent = np.ptp(world_points(source) @ right)
    result.location += Vector(right * 1.15 * extent)
    bpy.context.view_layer.update()
    line_width = 0.1 * mean_edge_length(result)  # the same lines on both sides
    for obj in (source, result):
        show_with_wireframe(obj, line_width)
    camera = frame(scene, (source, result), demo.view)
    for obj, report, title in ((source, before, "input"), (result, after, demo.title)):
        points = world_points(obj)
        center = points.mean(axis=0)
        depth = (points - center) @ up
        sizes = meshio.polygon_corners(obj.data)[1]
        shape = ("%s quads, %s triangles" % (format(int((sizes == 4).sum()), ","), format(int((sizes == 3).sum()), ","))
                 if (sizes == 4).any() else "Q mean %.2f, min angle %.1f°" % (report["q_mean"], report["min_angle_deg"]))
        text = "%s: %s vertices\n%s" % (title, format(report["vertices"], ","), shape)
        size = min(0.026 * camera.data.ortho_scale, 0.065 * extent)  # each label as wide as its object
        label(text, Vector(center + up * (depth.min() - 0.06 * extent)), rotation, size)
    render(scene, OUTPUT_DIR / demo.image)


for demo in DEMOS:
    run(demo)
