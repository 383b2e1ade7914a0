"""The _tessa module's conventions: numpy in and out, errors, the quality report, topology and files."""

import numpy as np
import pytest

import _tessa as tessa
from meshes import BOWTIE, EQUILATERAL, RIGHT_ISOSCELES, RIGHT_ISOSCELES_Q, TETRAHEDRON, square, torus

REPORT_KEYS = ["vertices", "faces", "min_angle_deg", "mean_min_angle_deg", "pct_angles_below_30", "max_angle_deg",
               "q_mean", "q_min", "hausdorff_pct_diag", "nonmanifold_edges", "boundary_loops", "components", "genus"]


def test_exceptions_are_tessa_types():
    assert issubclass(tessa.InputError, ValueError)
    assert tessa.InputError.__module__ == "tessa"
    assert issubclass(tessa.Cancelled, Exception)
    assert not issubclass(tessa.Cancelled, ValueError)
    assert tessa.Cancelled.__module__ == "tessa"


def test_version():
    assert tessa.__version__.count(".") == 2
    assert tuple(tessa.python_version) == __import__("sys").version_info[:2]


def test_report_keys_in_order():
    report = tessa.quality_report(*EQUILATERAL)
    assert list(report) == REPORT_KEYS
    for key in ["vertices", "faces", "nonmanifold_edges", "boundary_loops", "components", "genus"]:
        assert type(report[key]) is int, key
    for key in ["min_angle_deg", "mean_min_angle_deg", "pct_angles_below_30", "max_angle_deg", "q_mean", "q_min"]:
        assert type(report[key]) is float, key
    assert report["hausdorff_pct_diag"] is None


def test_equilateral_triangle():
    r = tessa.quality_report(*EQUILATERAL)
    assert r["vertices"] == 3 and r["faces"] == 1
    assert r["q_mean"] == pytest.approx(1.0, abs=1e-12)
    assert r["min_angle_deg"] == pytest.approx(60.0, abs=1e-12)
    assert r["max_angle_deg"] == pytest.approx(60.0, abs=1e-12)
    assert r["pct_angles_below_30"] == 0.0
    assert (r["boundary_loops"], r["components"], r["genus"], r["nonmanifold_edges"]) == (1, 1, 0, 0)


def test_right_isosceles_triangle():
    r = tessa.quality_report(*RIGHT_ISOSCELES)
    assert r["q_min"] == pytest.approx(RIGHT_ISOSCELES_Q, abs=1e-12)
    assert RIGHT_ISOSCELES_Q == pytest.approx(0.71744, abs=1e-5)
    assert r["min_angle_deg"] == pytest.approx(45.0, abs=1e-12)
    assert r["max_angle_deg"] == pytest.approx(90.0, abs=1e-12)


def test_mix_of_triangles():
    # Equilateral, right isosceles, and a collinear one: a third of the triangles has an angle below 30°.
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0],
                  [5, 0, 0], [6, 0, 0], [5, 1, 0],
                  [9, 0, 0], [10, 0, 0], [11, 0, 0]])
    F = np.arange(9).reshape(3, 3)
    r = tessa.quality_report(V, F)
    assert r["pct_angles_below_30"] == pytest.approx(100 / 3)
    assert r["q_mean"] == pytest.approx((1 + RIGHT_ISOSCELES_Q + 0) / 3, abs=1e-12)
    assert r["q_min"] == 0.0
    assert r["min_angle_deg"] == pytest.approx(0.0, abs=1e-12)
    assert r["max_angle_deg"] == pytest.approx(180.0, abs=1e-12)
    assert r["mean_min_angle_deg"] == pytest.approx((60 + 45 + 0) / 3, abs=1e-12)
    assert r["components"] == 3


def test_per_face_arrays():
    V = np.vstack([EQUILATERAL[0], RIGHT_ISOSCELES[0]])
    F = np.array([[0, 1, 2], [3, 4, 5]])
    Q = tessa.face_quality(V, F)
    assert Q.dtype == np.float64 and Q.shape == (2,)
    np.testing.assert_allclose(Q, [1.0, RIGHT_ISOSCELES_Q], atol=1e-12)
    A = tessa.face_angle_extremes(V, F)
    assert A.dtype == np.float64 and A.shape == (2, 2)
    np.testing.assert_allclose(A, [[60, 60], [45, 90]], atol=1e-12)


def test_closed_surfaces():
    r = tessa.quality_report(*torus(30, 12))
    assert (r["genus"], r["boundary_loops"], r["components"]) == (1, 0, 1)
    assert r["vertices"] == 360 and r["faces"] == 720
    r = tessa.quality_report(*TETRAHEDRON)
    assert (r["genus"], r["boundary_loops"]) == (0, 0)
    assert r["q_min"] == pytest.approx(1.0, abs=1e-12)


def test_undefined_genus_is_none():
    r = tessa.quality_report(*BOWTIE)
    assert r["genus"] is None
    assert r["boundary_loops"] == 2


@pytest.mark.parametrize("v_dtype", [np.float64, np.float32, np.int64])
@pytest.mark.parametrize("f_dtype", [np.int64, np.int32, np.uint32, np.int16])
def test_input_dtypes(v_dtype, f_dtype):
    V, F = square(3)
    V = (V * 4).astype(v_dtype)
    expected = tessa.quality_report((V * 1.0).astype(np.float64), F)
    assert tessa.quality_report(V, F.astype(f_dtype)) == expected


def test_lists_and_layouts():
    V, F = torus(12, 6)
    expected = tessa.quality_report(V, F)
    assert tessa.quality_report(V.tolist(), F.tolist()) == expected
    assert tessa.quality_report(np.asfortranarray(V), np.asfortranarray(F)) == expected
    padded = np.zeros((V.shape[0], 6))
    padded[:, ::2] = V
    assert tessa.quality_report(padded[:, ::2], F[::1]) == expected  # strided view


@pytest.mark.parametrize("V, F, fragment", [
    (np.zeros((3, 2)), [[0, 1, 2]], "V must have shape (n, 3), got (3, 2)"),
    (np.zeros(9), [[0, 1, 2]], "V must have shape (n, 3), got (9,)"),
    (np.zeros((1, 3, 3)), [[0, 1, 2]], "V must have shape (n, 3)"),
    (EQUILATERAL[0], [[0, 1, 2, 0]], "F must have shape (n, 3), got (1, 4)"),
    (EQUILATERAL[0], [[0.0, 1.0, 2.0]], "F must hold integers"),
    (EQUILATERAL[0], [[True, False, True]], "F must hold integers"),
    (np.array([["a", "b", "c"]] * 3), [[0, 1, 2]], "V must hold real numbers"),
    (EQUILATERAL[0].astype(complex), [[0, 1, 2]], "V must hold real numbers"),
    (None, [[0, 1, 2]], "V is None"),
    (EQUILATERAL[0], None, "F is None"),
    ([[0, 0, 0], [1, 0], [0, 1, 0]], [[0, 1, 2]], "V must be an array"),
    (EQUILATERAL[0], [[0, 1, 2], [0, 1]], "F must be an array"),
    (EQUILATERAL[0], np.array([[0, 1, 2**40]]), "beyond the 32-bit range"),
    (EQUILATERAL[0], [[0, 1, 3]], "face 0 references vertex 3, out of range"),
    (EQUILATERAL[0], [[0, -1, 2]], "face 0 references vertex -1, out of range"),
    (np.zeros((0, 3)), np.zeros((0, 3), int), "no vertices"),
    (EQUILATERAL[0], np.zeros((0, 3), int), "no faces"),
    (EQUILATERAL[0], [], "no faces"),
    ([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]], [[0, 1, 2]], "vertex 1 has a non-finite coordinate"),
    ([[0, 0, 0], [1, 0, np.inf], [0, 1, 0]], [[0, 1, 2]], "vertex 1 has a non-finite coordinate"),
    ([[0, 0, 0], [1e200, 0, 0], [0, 1, 0]], [[0, 1, 2]], "vertex 1 has a coordinate of magnitude"),
])
def test_bad_input_raises_input_error(V, F, fragment):
    with pytest.raises(tessa.InputError) as error:
        tessa.quality_report(V, F)
    assert fragment in str(error.value)
    with pytest.raises(ValueError):  # what callers that do not know tessa catch
        tessa.quality_report(V, F)


def test_other_functions_check_their_input():
    with pytest.raises(tessa.InputError, match="V must have shape"):
        tessa.face_quality(np.zeros((3, 4)), [[0, 1, 2]])
    with pytest.raises(tessa.InputError, match="out of range"):
        tessa.face_angle_extremes(EQUILATERAL[0], [[0, 1, 5]])
    with pytest.raises(tessa.InputError, match="out of range"):
        tessa.mesh_topology([[0, 1, 5]], 3)
    with pytest.raises(tessa.InputError, match="num_vertices"):
        tessa.mesh_topology([[0, 1, 2]], -1)
    with pytest.raises(tessa.InputError, match="progress"):
        tessa.quality_report(*EQUILATERAL, progress=42)


def test_reference_hausdorff():
    lower, upper = square(4), square(4, z=0.25)
    r = tessa.quality_report(*lower, reference=upper)
    assert r["hausdorff_pct_diag"] == pytest.approx(100 * 0.25 / np.sqrt(2), rel=1e-12)
    r = tessa.quality_report(*lower, reference=lower)
    assert 0 <= r["hausdorff_pct_diag"] < 1e-12
    # A list pair works as well as a tuple.
    r = tessa.quality_report(*lower, reference=[upper[0].tolist(), upper[1]])
    assert r["hausdorff_pct_diag"] == pytest.approx(100 * 0.25 / np.sqrt(2), rel=1e-12)


def test_reference_is_deterministic_and_threads_agree():
    mesh, reference = torus(40, 16), torus(33, 11, tube=0.45)
    one = tessa.quality_report(*mesh, reference=reference, threads=1)
    two = tessa.quality_report(*mesh, reference=reference, threads=2)
    assert one == two
    # The tubes' radii differ by 0.05, give or take the facets' sag, on a diagonal of about 7.
    assert 0.2 < one["hausdorff_pct_diag"] < 1.5


@pytest.mark.parametrize("reference, fragment", [
    ((EQUILATERAL[0],), "reference must be None or a (V, F) pair"),
    (EQUILATERAL[0], "reference must be None or a (V, F) pair"),
    ((np.zeros((3, 2)), [[0, 1, 2]]), "reference V must have shape (n, 3)"),
    ((EQUILATERAL[0], [[0, 1, 9]]), "reference mesh: face 0 references vertex 9"),
])
def test_bad_reference(reference, fragment):
    with pytest.raises(tessa.InputError) as error:
        tessa.quality_report(*EQUILATERAL, reference=reference)
    assert fragment in str(error.value)


def test_mesh_topology():
    t = tessa.mesh_topology(torus(10, 6)[1], 60)
    assert t == {"edges": 180, "boundary_edges": 0, "nonmanifold_edges": 0, "nonmanifold_vertices": 0,
                 "unreferenced_vertices": 0, "boundary_loops": 0, "components": 1, "orientable": True, "genus": 1}
    disc = tessa.mesh_topology(square(5)[1], 36)
    assert (disc["boundary_loops"], disc["boundary_edges"], disc["genus"]) == (1, 20, 0)
    pinched = tessa.mesh_topology(BOWTIE[1], 6)
    assert (pinched["boundary_loops"], pinched["nonmanifold_vertices"], pinched["genus"]) == (2, 1, None)
    assert pinched["unreferenced_vertices"] == 1
    book = tessa.mesh_topology(np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]], np.int32), 5)
    assert (book["nonmanifold_edges"], book["genus"]) == (1, None)
    empty = tessa.mesh_topology(np.zeros((0, 3), np.int64), 0)
    assert (empty["edges"], empty["components"]) == (0, 0)


@pytest.mark.parametrize("name, ascii", [("m.obj", True), ("m.off", True), ("m.ply", True), ("m.ply", False)])
def test_files_round_trip_exactly(tmp_path, name, ascii):
    V, F = torus(9, 7)
    V = V * np.pi * 1e-3 + 1 / 3  # digits no short decimal holds
    path = str(tmp_path / name)
    tessa.write_mesh(path, V, F, ascii=ascii)
    V2, F2 = tessa.read_mesh(path)
    assert V2.dtype == np.float64 and V2.shape == V.shape
    assert F2.dtype == np.int32 and F2.shape == F.shape
    assert np.array_equal(V2, V)
    assert np.array_equal(F2, F)


def test_read_polygons_and_points(tmp_path):
    path = tmp_path / "quads.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2/1 5/1 6/1 3/1\n")
    V, F = tessa.read_mesh(str(path))
    assert F.shape == (4, 3)
    assert tessa.mesh_topology(F, len(V))["boundary_loops"] == 1
    cloud = tmp_path / "cloud.obj"
    cloud.write_text("v 0 0 0\nv 1 2 3\n")
    V, F = tessa.read_mesh(str(cloud))
    assert V.shape == (2, 3) and F.shape == (0, 3)
    tessa.write_mesh(str(tmp_path / "cloud.ply"), V, F)
    V2, F2 = tessa.read_mesh(str(tmp_path / "cloud.ply"))
    assert np.array_equal(V2, V) and F2.shape == (0, 3)


def test_file_errors(tmp_path):
    with pytest.raises(tessa.InputError, match="cannot open the file"):
        tessa.read_mesh(str(tmp_path / "absent.obj"))
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(tessa.InputError, match="bad.off"):
        tessa.read_mesh(str(bad))
    with pytest.raises(tessa.InputError, match="unknown mesh format"):
        tessa.write_mesh(str(tmp_path / "m.xyz3"), *EQUILATERAL)
    with pytest.raises(tessa.InputError, match="out of range"):
        tessa.write_mesh(str(tmp_path / "m.obj"), EQUILATERAL[0], [[0, 1, 3]])
    with pytest.raises(tessa.InputError, match="no-such-dir"):
        tessa.write_mesh(str(tmp_path / "no-such-dir" / "m.ply"), *EQUILATERAL)
