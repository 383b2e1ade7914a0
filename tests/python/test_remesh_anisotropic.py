"""Anisotropic and quad-dominant remeshing from Python and from the CLI."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import _tessa as tessa
from meshes import square, torus

TESSA = Path(os.environ.get("TESSA_BUILD_DIR", "."), "bin", "tessa")
QUAD_KEYS = {"quads", "quad_triangles", "quad_area_pct", "quad_max_angle_deviation_deg"}


def thin_torus():
    return torus(160, 24, tube=0.3)


def test_thin_torus_is_closer_than_isotropic_at_the_same_count():
    V, F = thin_torus()
    V2, F2, report = tessa.remesh_anisotropic(V, F, vertices=600, anisotropy=0.1)
    _, _, isotropic = tessa.remesh_isotropic(V, F, vertices=600)
    assert F2.shape[1] == 3 and np.isfinite(V2).all()
    assert report["genus"] == 1 and report["components"] == 1 and report["nonmanifold_edges"] == 0
    assert abs(report["vertices"] - isotropic["vertices"]) <= 0.05 * isotropic["vertices"]
    assert report["hausdorff_pct_diag"] < 0.8 * isotropic["hausdorff_pct_diag"]
    assert {"curvature", "cvt", "extraction"} <= set(report["seconds"])
    assert not QUAD_KEYS & set(report)


# Lp-CVT's cells, squares along the principal directions when not stretched, pair into more quads.
@pytest.mark.parametrize("lp, anisotropy, min_quad_area_pct", [(0, 0.04, 60), (6, 0.0, 80)])
def test_quads_come_as_polygons_over_the_same_vertices(lp, anisotropy, min_quad_area_pct):
    V, F = torus(96, 32)
    V2, faces, report = tessa.remesh_anisotropic(V, F, vertices=1200, anisotropy=anisotropy, lp=lp, quads=True,
                                                 quad_angle=40)
    corners, sizes = faces
    assert corners.dtype == np.int32 and sizes.dtype == np.int32
    assert set(np.unique(sizes)) <= {3, 4} and sizes.sum() == len(corners)
    assert report["quads"] == (sizes == 4).sum() and report["quad_triangles"] == (sizes == 3).sum()
    # The report's counts are those of the triangles the quads are made of.
    assert report["faces"] == 2 * report["quads"] + report["quad_triangles"]
    assert report["quad_area_pct"] > min_quad_area_pct and report["quad_max_angle_deviation_deg"] <= 40
    edges, corner_edges = tessa.polygon_edges(corners, sizes, len(V2))
    assert (np.bincount(corner_edges) == 2).all()  # closed and manifold
    assert len(V2) - len(edges) + len(sizes) == 0  # a torus


@pytest.mark.parametrize("lp, min_q_mean", [(0, 0.85), (6, 0.75)])
def test_flat_input_gives_no_nan(lp, min_q_mean):
    # No curvature anywhere: the field's frames are arbitrary, and Lp-CVT's cells still valid squares.
    V, F = square(30)
    V2, F2, report = tessa.remesh_anisotropic(V, F, vertices=400, anisotropy=0.2, lp=lp)
    assert np.isfinite(V2).all() and np.abs(V2[:, 2]).max() == 0
    assert report["boundary_loops"] == 1 and report["q_mean"] > min_q_mean


@pytest.mark.parametrize("options, fragment", [
    (dict(vertices=100, anisotropy=-0.1), "anisotropy"),
    (dict(vertices=100, anisotropy=2.0), "anisotropy"),
    (dict(vertices=100, anisotropy=float("nan")), "anisotropy"),
    (dict(vertices=100, curvature_radius=-1), "curvature_radius"),
    (dict(vertices=100, lp=3), "lp, the Lp exponent"),
    (dict(vertices=100, lp=10), "lp, the Lp exponent"),
    (dict(vertices=100, lp=-2), "lp, the Lp exponent"),
    (dict(), "vertex count or edge length"),
    (dict(vertices=3), "at least 4"),
])
def test_bad_options_raise_input_error(options, fragment):
    V, F = torus(30, 10)
    with pytest.raises(tessa.InputError, match=fragment):
        tessa.remesh_anisotropic(V, F, **options)


def test_lp_quads_follow_a_face_field():
    V, F = square(30)
    direction = np.array([np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0])
    V2, (corners, sizes), report = tessa.remesh_anisotropic(
        V, F, vertices=600, anisotropy=0, lp=6, quads=True, field=np.tile(direction, (len(F), 1)))
    assert report["quad_area_pct"] > 80
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    quads = corners[starts[sizes == 4][:, None] + np.arange(4)]
    edges = V2[np.roll(quads, -1, axis=1)] - V2[quads]
    turn = np.degrees(np.arctan2(edges[..., 1], edges[..., 0])) - 30
    assert np.abs((turn + 45) % 90 - 45).mean() < 12
    with pytest.raises(tessa.InputError, match="one 3D direction per face"):
        tessa.remesh_anisotropic(V, F, vertices=100, lp=6, field=np.zeros((3, 3)))
    with pytest.raises(tessa.InputError, match="needs Lp-CVT"):
        tessa.remesh_anisotropic(V, F, vertices=100, field=np.zeros((len(F), 3)))


@pytest.mark.parametrize("lp", [0, 6])
def test_too_few_vertices_are_raised_to_keep_the_torus(lp):
    V, F = torus(30, 10)
    _, _, report = tessa.remesh_anisotropic(V, F, vertices=10, lp=lp)
    assert report["genus"] == 1 and report["components"] == 1
    assert report["refinements"] >= 1 and report["topology_kept"]


@pytest.mark.parametrize("lp", [0, 6])
def test_cancel(lp):
    V, F = torus(60, 20)
    with pytest.raises(tessa.Cancelled):
        tessa.remesh_anisotropic(V, F, vertices=500, lp=lp, progress=lambda fraction: fraction < 0.2)


def cli(*args):
    return subprocess.run([str(TESSA), *map(str, args)], capture_output=True, text=True, timeout=120,
                          stdin=subprocess.DEVNULL)


@pytest.mark.skipif(not TESSA.is_file(), reason="TESSA_BUILD_DIR/bin/tessa not found (run the tests through ctest)")
def test_cli_anisotropy_and_quads(tmp_path):
    V, F = torus(60, 20)
    source = tmp_path / "torus.ply"
    tessa.write_mesh(str(source), V, F)
    run = cli("remesh", source, tmp_path / "tri.obj", "--vertices", 600, "--anisotropy", 0.05)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["genus"] == 1 and not QUAD_KEYS & set(report)
    run = cli("remesh", source, tmp_path / "quads.obj", "--vertices", 600, "--anisotropy", 0.05, "--quads")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert QUAD_KEYS <= set(report) and report["quads"] > 0
    lines = (tmp_path / "quads.obj").read_text().splitlines()
    sizes = [len(line.split()) - 1 for line in lines if line.startswith("f ")]
    assert sizes.count(4) == report["quads"] and sizes.count(3) == report["quad_triangles"]
    # Read back, the quads are split into the triangles they were made of.
    V2, F2 = tessa.read_mesh(str(tmp_path / "quads.obj"))
    assert len(V2) == report["vertices"] and len(F2) == report["faces"]
    run = cli("remesh", source, tmp_path / "lp.obj", "--vertices", 600, "--anisotropy", 0, "--lp", 6, "--quads")
    assert run.returncode == 0, run.stderr
    lp = json.loads(run.stdout)
    assert lp["genus"] == 1 and lp["nonmanifold_edges"] == 0 and lp["quad_area_pct"] > report["quad_area_pct"]
    run = cli("remesh", source, tmp_path / "lp25.obj", "--vertices", 600, "--anisotropy", 0, "--lp", 6, "--quads",
              "--quad-angle", 25)
    assert run.returncode == 0, run.stderr
    strict = json.loads(run.stdout)
    assert 20 < strict["quad_max_angle_deviation_deg"] <= 25 < lp["quad_max_angle_deviation_deg"]
    field = tmp_path / "field.xyz"
    np.savetxt(field, np.tile([0.0, 0.0, 1.0], (len(F), 1)))
    run = cli("remesh", source, tmp_path / "field.obj", "--vertices", 600, "--anisotropy", 0, "--lp", 6, "--field", field)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["genus"] == 1
    run = cli("remesh", source, tmp_path / "curvature.obj", "--vertices", 600, "--anisotropy", 0, "--lp", 6)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "field.obj").read_text() != (tmp_path / "curvature.obj").read_text()
    np.savetxt(field, np.ones((len(F) - 1, 3)))
    run = cli("remesh", source, tmp_path / "bad.obj", "--vertices", 600, "--anisotropy", 0, "--lp", 6, "--field", field)
    assert run.returncode == 1 and "one 3D direction per face" in run.stderr, run.stderr
    for bad in (["--quads"], ["--lp", "6"], ["--anisotropy", "0", "--quad-angle", "25"], ["--anisotropy", "0.05", "--smoothing", "3"], ["--anisotropy", "-1"],
                ["--anisotropy", "0.05", "--field", field]):
        run = cli("remesh", source, tmp_path / "bad.obj", "--vertices", 600, *bad)
        assert run.returncode == 2, (bad, run.stderr)
    run = cli("remesh", source, tmp_path / "bad.obj", "--vertices", 600, "--anisotropy", 0.05, "--lp", 5)
    assert run.returncode == 1 and "Lp exponent" in run.stderr, run.stderr
