"""Remeshing from Python and from the CLI: results, reports, attributes, progress and errors."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import _tessa as tessa
from meshes import square, torus

KEYS = ["vertices", "faces", "min_angle_deg", "mean_min_angle_deg", "pct_angles_below_30", "max_angle_deg",
        "q_mean", "q_min", "hausdorff_pct_diag", "nonmanifold_edges", "boundary_loops", "components", "genus"]
TESSA = Path(os.environ.get("TESSA_BUILD_DIR", "."), "bin", "tessa")


def test_torus_keeps_genus_and_reports_against_the_input():
    V, F = torus(80, 30)
    V2, F2, report = tessa.remesh_isotropic(V, F, vertices=1200)
    assert V2.dtype == np.float64 and V2.shape[1] == 3 and F2.shape[1] == 3
    assert list(report)[:len(KEYS)] == KEYS
    assert report["genus"] == 1 and report["components"] == 1 and report["nonmanifold_edges"] == 0
    assert abs(report["vertices"] - 1200) <= 36
    assert report["q_mean"] >= 0.9
    assert 0 <= report["hausdorff_pct_diag"] < 0.5
    assert set(report["seconds"]) >= {"cvt", "extraction", "smoothing", "quality"}
    assert tessa.quality_report(V2, F2)["genus"] == 1


def test_too_few_vertices_are_raised_to_keep_the_topology():
    V, F = torus(40, 16)
    _, _, enough = tessa.remesh_isotropic(V, F, vertices=400)
    assert enough["refinements"] == 0 and enough["topology_kept"]
    _, _, report = tessa.remesh_isotropic(V, F, vertices=10)
    assert report["genus"] == 1 and report["components"] == 1
    assert report["refinements"] >= 1 and report["topology_kept"]


def test_edge_length_sets_the_resolution():
    V, F = square(30)
    _, _, coarse = tessa.remesh_isotropic(V, F, edge_length=0.1)
    _, _, fine = tessa.remesh_isotropic(V, F, edge_length=0.05)
    # Four times the vertices for half the edge length (an equilateral mesh of the unit square has
    # about 2/(√3·h²) vertices, plus its boundary).
    assert 3.2 < fine["vertices"] / coarse["vertices"] < 4.4
    assert fine["boundary_loops"] == 1


def test_density_weights_make_smaller_triangles():
    V, F = square(40)
    weights = np.where(V[:, 0] < 0.5, 16.0, 1.0)
    V2, F2, _ = tessa.remesh_isotropic(V, F, vertices=800, weights=weights)
    centroids = V2[F2].mean(axis=1)
    areas = 0.5 * np.linalg.norm(np.cross(V2[F2[:, 1]] - V2[F2[:, 0]], V2[F2[:, 2]] - V2[F2[:, 0]]), axis=1)
    dense, sparse = areas[centroids[:, 0] < 0.4].mean(), areas[centroids[:, 0] > 0.6].mean()
    # Edge length scales with density^(-1/4): areas with density^(-1/2), here a factor 4.
    assert 2.5 < sparse / dense < 6


def test_attributes_follow_the_surface():
    V, F = square(20)
    V2, F2, _ = tessa.remesh_isotropic(V, F, vertices=300)
    uv = V[F.reshape(-1), :2]  # a planar UV map, one row per corner
    weights = 2 * V[:, 0] + V[:, 1]
    new_weights, new_uv = tessa.transfer_attributes(V, F, V2, F2, vertex_values=weights, corner_values=uv)
    assert new_weights.shape == (len(V2),) and new_uv.shape == (3 * len(F2), 2)
    assert np.abs(new_weights - (2 * V2[:, 0] + V2[:, 1])).max() < 1e-9
    assert np.abs(new_uv - V2[F2.reshape(-1), :2]).max() < 1e-9


def test_fit_moves_the_vertices_off_the_surface_and_nearer_to_it():
    V, F = torus(80, 30)
    V_fit, F_fit, fitted = tessa.remesh_isotropic(V, F, vertices=800)
    V_on, F_on, on_surface = tessa.remesh_isotropic(V, F, vertices=800, fit=False)
    assert np.array_equal(F_fit, F_on) and not np.array_equal(V_fit, V_on)
    assert fitted["hausdorff_pct_diag"] < 0.8 * on_surface["hausdorff_pct_diag"]
    assert "fitting" in fitted["seconds"] and "fitting" not in on_surface["seconds"]
    _, _, lifted = tessa.remesh_anisotropic(V, F, vertices=800, fit=False)
    assert "fitting" not in lifted["seconds"]


def test_progress_and_cancel():
    V, F = torus(60, 20)
    seen = []
    tessa.remesh_isotropic(V, F, vertices=500, progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0
    with pytest.raises(tessa.Cancelled):
        tessa.remesh_isotropic(V, F, vertices=500, progress=lambda fraction: fraction < 0.2)


@pytest.mark.parametrize("options, fragment", [
    (dict(), "vertex count or edge length"),
    (dict(vertices=3), "at least 4"),
    (dict(vertices=10**9), "memory"),
    (dict(vertices=100, adaptivity=-1), "adaptivity"),
    (dict(vertices=100, sharp_edges=np.array([[0, 10**6]])), "sharp edge"),
])
def test_bad_options_raise_input_error(options, fragment):
    V, F = torus(30, 10)
    with pytest.raises(tessa.InputError, match=fragment):
        tessa.remesh_isotropic(V, F, **options)


def test_non_manifold_input_is_refused():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(tessa.InputError, match="non-manifold"):
        tessa.remesh_isotropic(V, F, vertices=50)


@pytest.mark.skipif(not TESSA.is_file(), reason="TESSA_BUILD_DIR/bin/tessa not found (run the tests through ctest)")
def test_cli_remesh_writes_the_mesh_and_prints_its_report(tmp_path):
    V, F = torus(60, 20)
    source, target = tmp_path / "torus.ply", tmp_path / "out.obj"
    tessa.write_mesh(str(source), V, F)
    run = subprocess.run([str(TESSA), "remesh", str(source), str(target), "--vertices", "600", "--threads", "2"],
                         capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert list(report) == KEYS
    V2, F2 = tessa.read_mesh(str(target))
    assert report["vertices"] == len(V2) and report["faces"] == len(F2) and report["genus"] == 1
    missing = subprocess.run([str(TESSA), "remesh", str(source), str(target)], capture_output=True, text=True, timeout=60)
    assert missing.returncode != 0 and "--vertices" in missing.stderr
    on_surface = subprocess.run([str(TESSA), "-q", "remesh", str(source), str(target), "--vertices", "600", "--no-fit"],
                                capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert on_surface.returncode == 0, on_surface.stderr
    assert json.loads(on_surface.stdout)["hausdorff_pct_diag"] > report["hausdorff_pct_diag"]
