"""tessa.quality_report in background Blender: the report against independently computed values,
the color attributes, errors and cancellation leaving the mesh untouched, and the job runner."""

import math
import os
import sys
import threading

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_testing as bt  # noqa: E402

tessa = bt.install_tessa()
from tessa import jobs, native, properties  # noqa: E402

_tessa = native.module()


def triangles_by_python(obj):
    """(V, F, triangle polygon) of obj's evaluated mesh, read element by element (not via meshio).

    The depsgraph's mesh itself, whose triangles are those Blender draws: a copy (to_mesh) may split
    non-planar quads along the other diagonal."""
    mesh = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    mesh.calc_loop_triangles()
    V = np.array([tuple(v.co) for v in mesh.vertices], dtype=np.float64)
    F = np.array([tuple(t.vertices) for t in mesh.loop_triangles], dtype=np.int64)
    P = np.array([t.polygon_index for t in mesh.loop_triangles])
    return V, F, P


def quality_by_numpy(V, F):
    """Q = 6·S/(√3·p·h) and the angles (degrees) of each triangle, from the definition."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    la, lb, lc = (np.linalg.norm(b - c, axis=1), np.linalg.norm(c - a, axis=1), np.linalg.norm(a - b, axis=1))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    Q = 6.0 * area / (math.sqrt(3.0) * 0.5 * (la + lb + lc) * np.maximum(np.maximum(la, lb), lc))
    def angle(opposite, s1, s2):
        return np.degrees(np.arccos(np.clip((s1**2 + s2**2 - opposite**2) / (2 * s1 * s2), -1, 1)))
    angles = np.stack([angle(la, lb, lc), angle(lb, lc, la), angle(lc, la, lb)], axis=1)
    return Q, angles


def euler_genus(V, F):
    edges = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    chi = len(V) - len(edges) + len(F)
    return chi


def run_report(name, **properties_):
    bt.activate(name)
    result = bpy.ops.tessa.quality_report(**properties_)
    assert result == {"FINISHED"}, result
    return properties.report_of(bpy.data.objects[name])


def close(a, b, rel=1e-5, abs_=1e-6):
    return abs(a - b) <= max(abs_, rel * abs(b))


def test_addon_is_installed_and_complete():
    assert tessa.bl_info["blender"] == (3, 4, 0) and tessa.bl_info["category"] == "Mesh"
    assert native.problem is None, native.problem
    assert tessa.InputError is _tessa.InputError and tessa.Cancelled is _tessa.Cancelled
    assert issubclass(tessa.InputError, ValueError)
    assert hasattr(bpy.types, "VIEW3D_PT_tessa_quality")
    assert bpy.types.VIEW3D_PT_tessa_quality.bl_category == "Tessa"
    assert "REGISTER" in bpy.types.TESSA_OT_quality_report.bl_options
    assert "UNDO" in bpy.types.TESSA_OT_quality_report.bl_options
    # The panel lists exactly the keys of the native report.
    bt.open_sample("primitives.blend")
    V, F, _ = triangles_by_python(bpy.data.objects["Icosphere"])
    assert [f.key for f in properties.REPORT_FIELDS] == list(_tessa.quality_report(V, F).keys())


def test_icosphere_report_matches_independent_values():
    bt.open_sample("primitives.blend")
    report = run_report("Icosphere")
    V, F, _ = triangles_by_python(bpy.data.objects["Icosphere"])
    assert report["vertices"] == 642 == len(V)
    assert report["faces"] == 1280 == len(F)
    assert report["genus"] == 0 and euler_genus(V, F) == 2
    assert report["boundary_loops"] == 0 and report["components"] == 1 and report["nonmanifold_edges"] == 0
    assert report["hausdorff_pct_diag"] is None
    Q, angles = quality_by_numpy(V, F)
    assert close(report["q_mean"], Q.mean()) and close(report["q_min"], Q.min())
    assert close(report["min_angle_deg"], angles.min()) and close(report["max_angle_deg"], angles.max())
    assert close(report["mean_min_angle_deg"], angles.min(axis=1).mean())
    assert close(report["pct_angles_below_30"], 100.0 * np.mean(angles.min(axis=1) < 30.0))
    direct = _tessa.quality_report(V, F)
    for key, value in direct.items():
        assert value is None and report[key] is None or close(report[key], value), (key, report[key], value)


def test_topology_of_torus_and_holed_grid():
    bt.open_sample("primitives.blend")
    torus = run_report("Torus")
    assert torus["genus"] == 1 and torus["boundary_loops"] == 0 and torus["components"] == 1
    assert torus["vertices"] == 48 * 12 and torus["faces"] == 2 * 48 * 12
    grid = run_report("HoledGrid")
    assert grid["boundary_loops"] == 2 and grid["genus"] == 0 and grid["components"] == 1
    assert grid["vertices"] == 11 * 11 - 1 and grid["faces"] == 2 * (100 - 4)


def test_quality_attributes_on_mixed_polygons():
    bt.open_sample("primitives.blend")
    run_report("Suzanne")
    mesh = bpy.data.objects["Suzanne"].data
    V, F, P = triangles_by_python(bpy.data.objects["Suzanne"])
    Q, _ = quality_by_numpy(V, F)
    worst = {}
    for q, polygon in zip(Q, P):
        worst[polygon] = min(q, worst.get(polygon, 1.0))
    q_attribute = mesh.attributes["tessa_quality_q"]
    assert (q_attribute.domain, q_attribute.data_type) == ("FACE", "FLOAT")
    polygon_q = np.array([d.value for d in q_attribute.data])
    expected = np.array([worst[p] for p in range(len(mesh.polygons))])
    assert np.allclose(polygon_q, expected, atol=1e-5), np.abs(polygon_q - expected).max()

    colors = mesh.attributes["tessa_quality"]
    assert (colors.domain, colors.data_type) == ("CORNER", "BYTE_COLOR")
    assert mesh.color_attributes.active_color_name == "tessa_quality"
    for polygon in mesh.polygons:
        q = expected[polygon.index]
        for loop in polygon.loop_indices:
            r, g, b, a = colors.data[loop].color_srgb
            # Red (Q = 0) → yellow (0.5) → green (1), in sRGB, to byte precision.
            assert abs(r - min(1.0, 2.0 * (1.0 - q))) < 0.01 and abs(g - min(1.0, 2.0 * q)) < 0.01, (q, r, g)
            assert b == 0.0 and a == 1.0


def test_hausdorff_to_a_reference_in_its_own_space():
    bt.open_sample("primitives.blend")
    sphere = bpy.data.objects["Icosphere"]
    same = run_report("Icosphere", reference="Icosphere")
    assert same["hausdorff_pct_diag"] is not None and same["hausdorff_pct_diag"] < 1e-6
    # The same mesh data, 1.1 times larger by the object transform: every point of one surface is
    # between 0.1·inradius and 0.1 from the other (both convex), the diagonal is 2.2·√3.
    larger = bpy.data.objects.new("Larger", sphere.data)
    bpy.context.scene.collection.objects.link(larger)
    larger.location = sphere.location
    larger.scale = (1.1, 1.1, 1.1)
    # The farthest points are the vertices of the larger sphere, 0.1 from the smaller's: exact to the
    # tolerance, 0.001 %, and to the single precision of Blender's coordinates.
    report = run_report("Icosphere", reference="Larger", hausdorff_tolerance=1e-5)
    expected = 100 * 0.1 / (2.2 * math.sqrt(3.0))
    measured = report["hausdorff_pct_diag"]
    assert expected * (1 - 1e-6) - 1e-3 <= measured <= expected * (1 + 1e-6), (measured, expected)
    assert sphere.tessa_quality.reference == "Larger"
    with bt.operator_error("reference", "Nothing"):
        bpy.ops.tessa.quality_report(reference="Nothing")


def test_report_of_the_evaluated_mesh_and_no_colors_when_faces_change():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    sphere.modifiers.new("Subdivision", "SUBSURF").levels = 1
    before = bt.mesh_snapshot(sphere.data)
    report = run_report("Icosphere")
    V, F, _ = triangles_by_python(sphere)
    assert report["vertices"] == len(V) > 642 and report["faces"] == len(F) == 2 * 3 * 1280
    bt.assert_same_snapshot(before, bt.mesh_snapshot(sphere.data))


def test_color_faces_off_keeps_the_mesh_data():
    bt.open_sample("primitives.blend")
    torus = bt.activate("Torus")
    before = bt.mesh_snapshot(torus.data)
    assert run_report("Torus", color_faces=False)["genus"] == 1
    bt.assert_same_snapshot(before, bt.mesh_snapshot(torus.data))


def test_mesh_without_faces_is_an_error_and_nothing_changes():
    bt.open_sample("malformed.blend")
    obj = bt.activate("LooseVertices")
    before = bt.mesh_snapshot(obj.data)
    with bt.operator_error("Quality Report", "no faces"):
        bpy.ops.tessa.quality_report()
    bt.assert_same_snapshot(before, bt.mesh_snapshot(obj.data))
    assert not obj.tessa_quality.valid


def test_nan_coordinate_is_an_error_and_the_previous_report_stays():
    bt.open_sample("primitives.blend")
    sphere = bt.activate("Icosphere")
    first = run_report("Icosphere")
    sphere.data.vertices[7].co.y = float("nan")
    before = bt.mesh_snapshot(sphere.data)
    colors_before = [tuple(d.color) for d in sphere.data.attributes["tessa_quality"].data]
    with bt.operator_error("vertex 7", "non-finite"):
        bpy.ops.tessa.quality_report()
    bt.assert_same_snapshot(before, bt.mesh_snapshot(sphere.data))
    assert colors_before == [tuple(d.color) for d in sphere.data.attributes["tessa_quality"].data]
    assert properties.report_of(sphere) == first


def test_degenerate_triangles_are_described():
    bt.open_sample("malformed.blend")
    report = run_report("Degenerate")
    assert report["faces"] == 7 and report["q_min"] == 0.0 and report["min_angle_deg"] == 0.0
    assert report["max_angle_deg"] == 180.0
    q = bpy.data.objects["Degenerate"].data.attributes["tessa_quality_q"].data
    assert [round(d.value, 6) for d in q][4:6] == [0.0, 0.0]


def test_panel_shows_every_key_of_the_active_objects_report():
    bt.open_sample("primitives.blend")
    panel = bpy.types.VIEW3D_PT_tessa_quality
    bt.activate("Torus")
    before = bt.draw_panel(panel)
    assert ("No report for 'Torus' yet", "NONE") in before.labels
    assert [idname for idname, _ in before.operators] == ["tessa.quality_report"]
    bpy.context.scene.tessa.quality_reference = bpy.data.objects["Icosphere"]
    assert bt.draw_panel(panel).operators[0][1].reference == "Icosphere"

    bpy.ops.tessa.quality_report(reference="Icosphere")
    report = properties.report_of(bpy.data.objects["Torus"])
    texts = [text for text, _ in bt.draw_panel(panel).labels]
    for field in properties.REPORT_FIELDS:
        index = texts.index(field.label)
        assert texts[index + 1] == properties.format_value(field, report[field.key]), field.key
    assert texts[texts.index("Genus") + 1] == "1" and texts[texts.index("Vertices") + 1] == "576"
    assert texts[texts.index("Hausdorff") + 1].endswith(" %")
    assert "Hausdorff to 'Icosphere'," in texts
    bt.activate("Suzanne")
    assert ("No report for 'Suzanne' yet", "NONE") in bt.draw_panel(panel).labels


def test_operator_needs_a_mesh_in_object_mode():
    bt.open_sample("primitives.blend")
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.tessa.quality_report.poll()
    bt.activate("Torus")
    assert bpy.ops.tessa.quality_report.poll()


def test_cancelled_progress_leaves_the_scene_unchanged():
    bt.open_sample("primitives.blend")
    torus = bt.activate("Torus")
    before = bt.mesh_snapshot(torus.data)
    original = jobs.JobOperator.__dict__["new_progress"]

    def cancelled_progress():
        progress = _tessa.Progress()
        progress.cancel()
        return progress

    jobs.JobOperator.new_progress = staticmethod(cancelled_progress)
    try:
        assert bpy.ops.tessa.quality_report() == {"CANCELLED"}
    finally:
        jobs.JobOperator.new_progress = original
    bt.assert_same_snapshot(before, bt.mesh_snapshot(torus.data))
    assert not torus.tessa_quality.valid
    assert bpy.ops.tessa.quality_report() == {"FINISHED"} and torus.tessa_quality.valid


def test_job_cancelled_while_running_on_its_thread():
    """The worker reaches its first progress report, the main thread cancels, the work stops."""
    bt.open_sample("spot.blend")
    spot = bpy.data.objects["Spot"]
    from tessa import meshio
    mesh = meshio.read_triangles(spot, bpy.context.evaluated_depsgraph_get())
    reached, resume = threading.Event(), threading.Event()

    def on_report(fraction):
        reached.set()
        resume.wait(30)

    def compute(inputs, progress):
        return _tessa.quality_report(inputs.V, inputs.F, reference=(inputs.V, inputs.F), progress=progress)

    job = jobs.Job(compute, mesh, _tessa.Progress(on_report))
    job.start()
    assert reached.wait(30), "the job never reported progress"
    assert not job.done
    job.cancel()
    resume.set()
    assert job.wait(30), "the job did not stop after cancel()"
    assert job.cancelled and isinstance(job.error, tessa.Cancelled) and job.result is None

    # The same work, not cancelled, finishes with the report.
    finished = jobs.Job(compute, mesh, _tessa.Progress())
    finished.start()
    assert finished.wait(60) and finished.error is None and not finished.cancelled
    assert finished.result["faces"] == 5856 and finished.result["hausdorff_pct_diag"] < 1e-6


bt.run_tests(dict(globals()))
