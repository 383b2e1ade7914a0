"""How fast meshes move between Blender and Tessa's engine: a 1M-vertex, 2M-triangle grid from numpy
into a new mesh datablock, from the evaluated object back to numpy, and through two _tessa calls.

    blender -b --factory-startup --python bench/bench_meshio.py -- BUILD/addon [REPEATS]

BUILD/addon is the staged add-on of a build (the folder holding tessa/ with its _tessa module).
Prints a table of the best and median wall-clock time of each step over REPEATS runs (default 3),
with the machine's load average before and after. For comparison, it also builds the same mesh the
way new_mesh did before it took its edges from _tessa.polygon_edges: Blender's
Mesh.update(calc_edges=True).
"""

import datetime
import os
import platform
import statistics
import sys
import time

import bpy
import numpy as np

arguments = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if not arguments:
    sys.exit("usage: blender -b --factory-startup --python bench/bench_meshio.py -- BUILD/addon [REPEATS]")
sys.path.insert(0, os.path.abspath(arguments[0]))
REPEATS = int(arguments[1]) if len(arguments) > 1 else 3

from tessa import meshio, native  # noqa: E402

_tessa = native.module()


def wavy_grid(side):
    """side × side vertices on a wavy sheet, two triangles per grid cell."""
    u = np.linspace(-1.0, 1.0, side)
    x, y = np.meshgrid(u, u)
    V = np.stack([x.ravel(), y.ravel(), 0.1 * np.sin(9 * x.ravel()) * np.cos(7 * y.ravel())], axis=1)
    index = np.arange(side * side, dtype=np.int32).reshape(side, side)
    a, b = index[:-1, :-1].ravel(), index[:-1, 1:].ravel()
    c, d = index[1:, 1:].ravel(), index[1:, :-1].ravel()
    return V, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])


def timed(step):
    start = time.perf_counter()
    result = step()
    return time.perf_counter() - start, result


def new_mesh_with_blenders_edges(name, V, F):
    """new_mesh's copies, then Blender's own edge computation."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(V))
    mesh.vertices.foreach_set("co", V.astype(np.float32).ravel())
    mesh.loops.add(F.size)
    mesh.loops.foreach_set("vertex_index", F.astype(np.uint32).ravel())
    mesh.polygons.add(len(F))
    mesh.polygons.foreach_set("loop_start", np.arange(0, F.size, 3, dtype=np.uint32))
    mesh.polygons.foreach_set("loop_total", np.full(len(F), 3, dtype=np.uint32))
    mesh.update(calc_edges=True)
    return mesh


def cpu_name():
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            return next(line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name"))
    except (OSError, StopIteration):
        return platform.processor() or "unknown CPU"


V, F = wavy_grid(1000)
times = {}
load_before = os.getloadavg()
for _ in range(REPEATS):
    t, mesh = timed(lambda: meshio.new_mesh("Grid", V, F))
    times.setdefault("numpy → new mesh datablock (new_mesh)", []).append(t)
    t, (edges, _) = timed(lambda: _tessa.polygon_edges(F.ravel(), np.full(len(F), 3), len(V)))
    times.setdefault("of which _tessa.polygon_edges", []).append(t)
    assert len(edges) == len(mesh.edges)
    t, blenders = timed(lambda: new_mesh_with_blenders_edges("Grid by Blender", V, F))
    times.setdefault("for comparison: the same with update(calc_edges=True)", []).append(t)
    assert len(blenders.edges) == len(mesh.edges)
    bpy.data.meshes.remove(blenders)
    t, repaired = timed(lambda: mesh.validate(clean_customdata=False))
    times.setdefault("optional Blender Mesh.validate() of it", []).append(t)
    assert not repaired, "Blender's validate() had to repair the mesh"
    obj = bpy.data.objects.new("Grid", mesh)
    bpy.context.scene.collection.objects.link(obj)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    t, read = timed(lambda: meshio.read_triangles(obj, depsgraph))
    times.setdefault("evaluated mesh → numpy (read_triangles)", []).append(t)
    # read_triangles lists them in its canonical order: from each one's smallest vertex, sorted.
    turned = F[np.arange(len(F))[:, None], (np.argmin(F, axis=1)[:, None] + np.arange(3)) % 3]
    assert np.array_equal(read.F, turned[np.lexsort(turned.T[::-1])])
    assert np.array_equal(read.V, V.astype(np.float32))
    t, _ = timed(lambda: _tessa.face_quality(read.V, read.F))
    times.setdefault("_tessa.face_quality", []).append(t)
    t, report = timed(lambda: _tessa.quality_report(read.V, read.F))
    times.setdefault("_tessa.quality_report (no Hausdorff)", []).append(t)
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)

load_after = os.getloadavg()

print()
print("meshio benchmark: %s vertices, %s triangles, best and median of %d runs"
      % (format(len(V), ","), format(len(F), ","), REPEATS))
print("load average (1, 5, 15 min) before: %.1f %.1f %.1f, after: %.1f %.1f %.1f" % (load_before + load_after))
print("%s, %d cores, Blender %s, Python %s, %s" % (cpu_name(), os.cpu_count(), bpy.app.version_string,
                                                   platform.python_version(), datetime.date.today()))
print()
print("| step | best (s) | median (s) |")
print("|---|---|---|")
for step, values in times.items():
    print("| %s | %.3f | %.3f |" % (step, min(values), statistics.median(values)))
print()
print("report: q_mean %.4f, genus %s, boundary loops %d"
      % (report["q_mean"], report["genus"], report["boundary_loops"]))
