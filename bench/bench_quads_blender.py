"""Quad-dominant remeshing: Tessa's anisotropic remesher with quads, in its 6D-lift mode and in its
Lp-CVT mode (p = 6, anisotropy 0, quads within 90° ± 25°: the Quad-dominant preset's), against Blender's QuadriFlow at the
same face count, on fandisk and Spot. For each result: quads, the quads' share of the area, the
share of quad corners and of whole quads within 90° ± 25°, the largest deviation, the topology of
its triangulation (non-manifold edges / genus), its Hausdorff distance to the input (% of the
diagonal) and the time. Prints a Markdown table:

    blender -b --factory-startup --python bench/bench_quads_blender.py -- MESHES_DIR ADDON_DIR
"""

import sys
import time

import bpy
import numpy as np

CASES = [("fandisk.off", 2000), ("fandisk.off", 5000), ("spot.obj", 2000), ("spot.obj", 5000)]


def polygon_stats(tessa, V, corners, sizes, reference):
    """(quads, quad area %, % of quad corners and % of quads within 90° ± 25°, max deviation, quality report)."""
    from tessa.operators.remesh import fan_triangles
    F, polygon_of, _ = fan_triangles(corners, sizes)
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    is_quad = sizes[polygon_of] == 4
    starts = (np.cumsum(sizes) - sizes)[sizes == 4]
    quad = corners[starts[:, None] + np.arange(4)]
    P = V[quad]
    u, w = np.roll(P, -1, axis=1) - P, np.roll(P, 1, axis=1) - P
    cosine = (u * w).sum(axis=2) / (np.linalg.norm(u, axis=2) * np.linalg.norm(w, axis=2))
    deviation = np.abs(np.degrees(np.arccos(np.clip(cosine, -1, 1))) - 90)
    report = tessa.quality_report(V, F, reference=reference)
    return (len(quad), 100 * area[is_quad].sum() / area.sum(), 100 * (deviation <= 25).mean() if len(quad) else 0,
            100 * (deviation.max(axis=1) <= 25).mean() if len(quad) else 0, deviation.max() if len(quad) else 0, report)


def quadriflow(tessa, V, F, faces):
    mesh = bpy.data.meshes.new("input")
    mesh.from_pydata(V.tolist(), [], F.tolist())
    obj = bpy.data.objects.new("input", mesh)
    bpy.context.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    start = time.perf_counter()
    with bpy.context.temp_override(active_object=obj, object=obj, selected_objects=[obj]):
        bpy.ops.object.quadriflow_remesh(target_faces=int(faces), use_preserve_sharp=True, use_preserve_boundary=True)
    seconds = time.perf_counter() - start
    result = obj.data
    W = np.empty(len(result.vertices) * 3)
    result.vertices.foreach_get("co", W)
    sizes = np.empty(len(result.polygons), dtype=np.int32)
    result.polygons.foreach_get("loop_total", sizes)
    corners = np.empty(len(result.loops), dtype=np.int32)
    result.loops.foreach_get("vertex_index", corners)
    bpy.data.objects.remove(obj)
    return W.reshape(-1, 3), corners, sizes, seconds


def main():
    meshes, addon = sys.argv[sys.argv.index("--") + 1:][:2]
    sys.path.insert(0, addon)
    from tessa import native
    tessa = native.module()
    print("| mesh | vertices | method | polygons | quads | quad area % | corners within 90° ± 25° % "
          "| quads within 90° ± 25° % | max deviation ° | nm/genus | Hausdorff % | s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, vertices in CASES:
        V, F = tessa.read_mesh(f"{meshes}/{name}")
        rows = []
        for method, options in (("Tessa quads", {}), ("Tessa Lp-CVT quads", dict(lp=6, anisotropy=0.0, quad_angle=25.0))):
            start = time.perf_counter()
            W, (corners, sizes), _ = tessa.remesh_anisotropic(V, F, vertices=vertices, quads=True, report=False, **options)
            rows.append((method, W, corners, sizes, time.perf_counter() - start))
        rows.append(("QuadriFlow", *quadriflow(tessa, V, F, len(rows[0][3]))))
        for method, W, corners, sizes, seconds in rows:
            quads, area, within, whole, worst, report = polygon_stats(tessa, W, corners, sizes, (V, F))
            print(f"| {name} | {vertices} | {method} | {len(sizes)} | {quads} | {area:.1f} | {within:.1f} | {whole:.1f} "
                  f"| {worst:.1f} | {report['nonmanifold_edges']}/{report['genus']} | {report['hausdorff_pct_diag']:.3f} "
                  f"| {seconds:.2f} |", flush=True)


main()
