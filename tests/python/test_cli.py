"""The tessa command-line tool: `tessa report`, its JSON, exit codes and Ctrl-C."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

import _tessa as tessa
from meshes import EQUILATERAL, square, torus

BUILD = os.environ.get("TESSA_BUILD_DIR")
TESSA = Path(BUILD or ".", "bin", "tessa")
pytestmark = pytest.mark.skipif(not TESSA.is_file(),
                                reason="TESSA_BUILD_DIR/bin/tessa not found (run the tests through ctest)")

KEYS = ["vertices", "faces", "min_angle_deg", "mean_min_angle_deg", "pct_angles_below_30", "max_angle_deg",
        "q_mean", "q_min", "hausdorff_pct_diag", "nonmanifold_edges", "boundary_loops", "components", "genus"]


def tessa_cli(*args, timeout=120):
    return subprocess.run([str(TESSA), *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def write(tmp_path, name, V, F, ascii=False):
    path = tmp_path / name
    tessa.write_mesh(str(path), V, F, ascii=ascii)
    return path


def test_report_prints_one_json_object(tmp_path):
    V, F = torus(24, 10)
    run = tessa_cli("report", write(tmp_path, "torus.obj", V, F))
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert list(report) == KEYS
    assert report["hausdorff_pct_diag"] is None
    assert (report["vertices"], report["faces"], report["genus"], report["boundary_loops"]) == (240, 480, 1, 0)
    # The CLI and the module share one report: the same numbers to the last digit.
    assert report == tessa.quality_report(V, F)
    assert run.stderr == ""  # no progress when stderr is not a terminal


def test_report_with_reference(tmp_path):
    lower = write(tmp_path, "lower.ply", *square(4))
    upper = write(tmp_path, "upper.off", *square(4, z=0.25), ascii=True)
    run = tessa_cli("report", lower, "--reference", upper)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["hausdorff_pct_diag"] == pytest.approx(100 * 0.25 / np.sqrt(2), rel=1e-12)
    assert report["boundary_loops"] == 1


def test_global_options(tmp_path):
    path = write(tmp_path, "t.ply", *torus(30, 12))
    plain = tessa_cli("report", path)
    for args in (["--threads", 1, "report", path], ["-q", "report", path], ["report", path, "--threads", 2],
                 ["--quiet", "--threads", 0, "report", path]):
        run = tessa_cli(*args)
        assert run.returncode == 0, (args, run.stderr)
        assert json.loads(run.stdout) == json.loads(plain.stdout)
    version = tessa_cli("--version")
    assert version.returncode == 0 and version.stdout.strip() == tessa.__version__
    help_text = tessa_cli("--help")
    assert help_text.returncode == 0 and "report" in help_text.stdout


@pytest.mark.parametrize("args", [[], ["frobnicate"], ["report"], ["--threads", "-1", "report", "x.obj"],
                                  ["--threads", "many", "report", "x.obj"], ["report", "x.obj", "--bogus"]])
def test_usage_errors_exit_2(args):
    run = tessa_cli(*args)
    assert run.returncode == 2, run
    assert run.stdout == "" or "Usage" in run.stdout or "usage" in run.stdout.lower()
    assert run.stderr.strip()


@pytest.mark.parametrize("name, contents, message", [
    ("missing.obj", None, "cannot open the file"),
    ("broken.obj", "v 0 0 0\nv 1 0\n", "line 2: expected a number"),
    ("broken.off", "OFF\n3 1 0\n0 0 0\n", "more than the file holds"),
    ("broken.ply", "ply\nformat ascii 1.0\nproperty float x\n", "a property before any element"),
    ("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "the mesh has no faces"),
    ("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite coordinate"),
    ("mesh.stl", "solid x\nendsolid x\n", "unknown mesh format"),
])
def test_bad_files_exit_1(tmp_path, name, contents, message):
    path = tmp_path / name
    if contents is not None:
        path.write_text(contents)
    run = tessa_cli("report", path)
    assert run.returncode == 1, run
    assert run.stdout == ""
    assert run.stderr.startswith("tessa: error: ")
    assert message in run.stderr
    assert name in run.stderr
    assert run.stderr.count("\n") == 1  # one readable line


def test_bad_reference_exits_1(tmp_path):
    mesh = write(tmp_path, "m.obj", *EQUILATERAL)
    (tmp_path / "ref.obj").write_text("v 0 0 0\n")
    run = tessa_cli("report", mesh, "--reference", tmp_path / "ref.obj")
    assert run.returncode == 1
    assert "ref.obj': the mesh has no faces" in run.stderr


def handles_sigint(pid):
    """Whether the process has installed its SIGINT handler (bit 2 of SigCgt in /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) & (1 << (signal.SIGINT - 1)))
    return False


def test_ctrl_c_cancels_with_exit_130(tmp_path):
    mesh = write(tmp_path, "big.ply", *torus(400, 200))
    reference = write(tmp_path, "ref.ply", *torus(300, 150, tube=0.45))
    process = subprocess.Popen([str(TESSA), "--threads", "1", "report", str(mesh), "--reference", str(reference)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 30
        while process.poll() is None and not handles_sigint(process.pid):
            assert time.monotonic() < deadline, "tessa never installed its Ctrl-C handler"
            time.sleep(0.001)
        assert process.poll() is None, "tessa finished before it could be interrupted"
        process.send_signal(signal.SIGINT)
        stdout, stderr = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, stderr
    assert "cancelled" in stderr
    assert stdout == ""


SUZANNE = Path(__file__).resolve().parents[3] / "shared" / "data" / "meshes" / "suzanne.obj"


@pytest.mark.skipif(not SUZANNE.is_file(), reason="needs the shared test mesh suzanne.obj (absent in a fresh clone)")
def test_anisotropic_topology_advice_is_a_lower_anisotropy(tmp_path):
    # Suzanne (507 vertices, eyes set into the head) at 1,000 vertices: the default 6D lift closes two
    # of her boundary loops and says what to lower; the weaker lift it suggests keeps her three parts
    # and four boundary loops at the same count.
    strong = tessa_cli("remesh", SUZANNE, tmp_path / "strong.obj", "--vertices", 1000, "--anisotropy", 0.04)
    assert strong.returncode == 0, strong.stderr
    assert "topology differs" in strong.stderr and "or a lower --anisotropy" in strong.stderr
    weak = tessa_cli("remesh", SUZANNE, tmp_path / "weak.obj", "--vertices", 1000, "--anisotropy", 0.005)
    assert weak.returncode == 0, weak.stderr
    assert "topology differs" not in weak.stderr
    report = json.loads(weak.stdout)
    assert (report["components"], report["boundary_loops"], report["genus"]) == (3, 4, 0)
    isotropic = tessa_cli("remesh", SUZANNE, tmp_path / "iso.obj", "--vertices", 100)
    assert "or a lower --anisotropy" not in isotropic.stderr

