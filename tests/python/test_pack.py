"""Packing from Python and the CLI: _tessa.pack_in_container, _tessa.pack_on_surface, tessa
pack-volume and pack-surface (their JSON), errors and determinism."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import _tessa as tessa
from meshes import TETRAHEDRON, grid

BUILD = os.environ.get("TESSA_BUILD_DIR")
TESSA = Path(BUILD or ".", "bin", "tessa")

CUBE = (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]], float),
        np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                  [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]]))


def sphere(n=16, radius=1.0):
    """A UV sphere (poles closed by the grid's wrap) of the given radius."""
    def position(u, v):
        theta, phi = np.pi * (0.02 + 0.96 * v), 2 * np.pi * u
        return radius * np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], axis=1)
    V, F = grid(n, n, True, False, position)
    # Close the two end rings with a vertex each.
    top, bottom = len(V), len(V) + 1
    V = np.vstack([V, [[0, 0, radius]], [[0, 0, -radius]]])
    ring0, ring1 = np.arange(n), np.arange(n) + n * n
    caps = [[top, ring0[(k + 1) % n], ring0[k]] for k in range(n)] + \
           [[bottom, ring1[k], ring1[(k + 1) % n]] for k in range(n)]
    return V, np.vstack([F, caps])


def hexagon(r=0.2, h=0.01):
    angles = np.arange(6) * np.pi / 3
    ring = np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1)
    V = np.vstack([np.c_[ring, np.zeros(6)], np.c_[ring, np.full(6, h)]])
    F = [[0, k + 1, k] for k in range(1, 5)] + [[6, 6 + k, 7 + k] for k in range(1, 5)]
    F += [[k, (k + 1) % 6, 6 + (k + 1) % 6] for k in range(6)] + [[k, 6 + (k + 1) % 6, 6 + k] for k in range(6)]
    return V, np.array(F)


def test_counted_container_packing():
    result = tessa.pack_in_container(*CUBE, [TETRAHEDRON], count=6, iterations=30)
    assert result["sources"].shape == (6,) and result["sources"].dtype == np.int32
    assert result["matrices"].shape == (6, 4, 4)
    assert np.all(result["matrices"][:, 3] == [0, 0, 0, 1])
    # Every corner of every placed tetrahedron lies in the cube.
    corners = np.einsum("kij,nj->kni", result["matrices"][:, :3, :3], TETRAHEDRON[0]) + result["matrices"][:, None, :3, 3]
    assert corners.min() >= -1e-9 and corners.max() <= 1 + 1e-9
    # Uniform scale: the common one.
    scales = np.linalg.norm(result["matrices"][:, :3, 0], axis=1)
    assert np.allclose(scales, result["scale"])
    assert 0 < result["density"] < 1


def test_container_packing_is_deterministic():
    a = tessa.pack_in_container(*CUBE, [TETRAHEDRON], count=5, iterations=15, seed=3)
    b = tessa.pack_in_container(*CUBE, [TETRAHEDRON], count=5, iterations=15, seed=3)
    assert np.array_equal(a["matrices"], b["matrices"]) and np.array_equal(a["sources"], b["sources"])


def test_surface_packing_tiles_the_sphere():
    result = tessa.pack_on_surface(*sphere(24), [hexagon()], iterations=15)
    n = len(result["sources"])
    assert n > 20
    scales = np.linalg.norm(result["matrices"][:, :3, 0], axis=1)
    assert scales.min() >= 0.8 - 1e-12 and scales.max() <= 1.2 + 1e-12
    assert 0.4 < result["coverage"] < 1


def cylinder(n=32, height=3.0):
    """An open tube of radius 1 around the Z axis."""
    return grid(n, n // 2, True, False, lambda u, v: np.stack(
        [np.cos(2 * np.pi * u), np.sin(2 * np.pi * u), height * v], axis=1))


def x_axes(result):
    return result["matrices"][:, :3, 0] / np.linalg.norm(result["matrices"][:, :3, 0], axis=1)[:, None]


def test_surface_tiles_follow_the_directions():
    V, F = cylinder()
    # Around the tube: the tiles' X axes turn with it.
    around = np.stack([-V[:, 1], V[:, 0], np.zeros(len(V))], axis=1)
    result = tessa.pack_on_surface(V, F, [hexagon()], iterations=8, directions=around)
    centres = result["matrices"][:, :3, 3]
    expected = np.stack([-centres[:, 1], centres[:, 0], np.zeros(len(centres))], axis=1)
    expected /= np.linalg.norm(expected, axis=1)[:, None]
    assert len(centres) > 20
    assert np.all(np.einsum("ij,ij->i", x_axes(result), expected) > 0.99)
    # Along the direction of least curvature: the tube's axis.
    aligned = tessa.pack_on_surface(V, F, [hexagon()], iterations=8, align_to_curvature=True)
    assert np.all(np.abs(x_axes(aligned)[:, 2]) > 0.99)
    free = tessa.pack_on_surface(V, F, [hexagon()], iterations=8)
    assert not np.all(np.abs(x_axes(free)[:, 2]) > 0.99)


def test_preview_sees_each_layout():
    layouts = []
    result = tessa.pack_in_container(*CUBE, [TETRAHEDRON], count=4, iterations=10, preview=layouts.append)
    assert len(layouts) >= 5
    assert all(layout["matrices"].shape == (4, 4, 4) and 0 < layout["density"] < 1 for layout in layouts)
    assert max(layout["scale"] for layout in layouts) == result["scale"]
    shown = []
    tessa.pack_on_surface(*sphere(16), [hexagon()], iterations=4, preview=lambda layout: shown.append(layout["coverage"]))
    assert len(shown) == 4 and all(0 < c < 1 for c in shown)

    def closed(layout):
        raise KeyError("preview window closed")

    with pytest.raises(KeyError, match="preview window closed"):
        tessa.pack_on_surface(*sphere(16), [hexagon()], iterations=4, preview=closed)


def test_errors_are_input_errors():
    with pytest.raises(tessa.InputError, match="no objects"):
        tessa.pack_in_container(*CUBE, [])
    with pytest.raises(tessa.InputError, match="not closed"):
        tessa.pack_in_container(CUBE[0], CUBE[1][:-1], [TETRAHEDRON], count=2)
    with pytest.raises(tessa.InputError, match="sequence of"):
        tessa.pack_on_surface(*CUBE, "tiles")
    with pytest.raises(tessa.InputError, match="larger than the surface"):
        tessa.pack_on_surface(*CUBE, [hexagon(r=5)])


@pytest.mark.skipif(not TESSA.is_file(), reason="TESSA_BUILD_DIR/bin/tessa not found (run the tests through ctest)")
def test_cli_writes_the_instances(tmp_path):
    tessa.write_mesh(str(tmp_path / "cube.obj"), *CUBE)
    tessa.write_mesh(str(tmp_path / "tet.obj"), *TETRAHEDRON)
    out = tmp_path / "out.json"
    run = subprocess.run([str(TESSA), "pack-volume", tmp_path / "cube.obj", tmp_path / "tet.obj", "-o", out,
                          "--count", "4", "--iterations", "20", "--seed", "2"],
                         capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert run.returncode == 0, run.stderr
    written = json.loads(out.read_text())
    assert list(written) == ["instances", "density", "seconds"]
    assert len(written["instances"]) == 4
    assert set(written["instances"][0]) == {"source", "matrix"}
    module = tessa.pack_in_container(*CUBE, [TETRAHEDRON], count=4, iterations=20, seed=2)
    assert np.allclose([i["matrix"] for i in written["instances"]], module["matrices"])
    assert json.loads(run.stdout)["instances"] == 4

    fixed = subprocess.run([str(TESSA), "pack-volume", tmp_path / "cube.obj", tmp_path / "tet.obj", "-o", out,
                            "--count", "4", "--iterations", "10", "--no-rotate"],
                           capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert fixed.returncode == 0, fixed.stderr
    for instance in json.loads(out.read_text())["instances"]:
        linear = np.array(instance["matrix"])[:3, :3]
        assert np.allclose(linear, linear[0, 0] * np.eye(3))

    tessa.write_mesh(str(tmp_path / "tube.obj"), *cylinder())
    tessa.write_mesh(str(tmp_path / "hexagon.obj"), *hexagon())
    along = subprocess.run([str(TESSA), "pack-surface", tmp_path / "tube.obj", tmp_path / "hexagon.obj", "-o", out,
                            "--iterations", "8", "--align-to-curvature"],
                           capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert along.returncode == 0, along.stderr
    axes = np.array([instance["matrix"] for instance in json.loads(out.read_text())["instances"]])[:, :3, 0]
    assert np.all(np.abs(axes[:, 2]) > 0.99 * np.linalg.norm(axes, axis=1))

    bad = subprocess.run([str(TESSA), "pack-surface", tmp_path / "cube.obj", tmp_path / "tet.obj", "-o", out,
                          "--scale-range", "2", "1"], capture_output=True, text=True, timeout=300,
                         stdin=subprocess.DEVNULL)
    assert bad.returncode == 1 and "scale range" in bad.stderr
