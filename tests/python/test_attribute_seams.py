"""_tessa.transfer_attributes across UV seams: a chart that meets itself (a tube unrolled along one
seam, a torus's two seams) gives no new triangle corners from both sides of the seam."""

import numpy as np

import _tessa as tessa
from meshes import torus


def unrolled_uv(n_around, n_tube):
    """Per corner of meshes.torus's triangles, its (u, v) in [0, 1]², cut along u = 0 and v = 0."""
    i, j = (a.ravel() for a in np.meshgrid(np.arange(n_around), np.arange(n_tube)))
    # The corners a, b, c and a, c, d of each grid cell, as meshes.grid orders them.
    a, b, c, d = (np.stack([(i + di) / n_around, (j + dj) / n_tube], axis=1) for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)))
    return np.concatenate([np.stack([a, b, c], axis=1), np.stack([a, c, d], axis=1)]).reshape(-1, 2)


def test_torus_seams_are_not_bridged():
    V, F = torus(48, 16)
    uv = unrolled_uv(48, 16)
    assert np.ptp(uv.reshape(-1, 3, 2), axis=1).max() <= 1 / 16 + 1e-12
    V2, F2, _ = tessa.remesh_isotropic(V, F, vertices=1500)
    _, new_uv = tessa.transfer_attributes(V, F, V2, F2, corner_values=uv)
    span = np.ptp(new_uv.reshape(-1, 3, 2), axis=1)  # (u, v) range of each new triangle
    # The torus has one chart that meets itself along both seams: a triangle with corners from both
    # sides would span almost all of [0, 1].
    assert span.max() < 0.2, span.max()
    # Away from the seams, the corners are interpolated: the new u is the angle around the axis.
    u = (np.arctan2(V2[F2, 1], V2[F2, 0]) / (2 * np.pi)) % 1.0
    inside = (u > 0.05).all(axis=1) & (u < 0.95).all(axis=1)
    assert inside.mean() > 0.8
    assert np.abs(new_uv.reshape(-1, 3, 2)[inside, :, 0] - u[inside]).max() < 1e-3  # chords vs. arcs


def test_a_corner_across_a_seam_extends_the_chart_where_it_crosses():
    # A flat strip of three columns, x in [-1, 0], [0, 1] and [1, 2]. The left column is a chart of
    # its own (u = 5 + x); the right chart has u = x on [0, 1] and u = 1 + 3 (x - 1) on [1, 2]; v = y.
    xs = [-1.0, 0.0, 1.0, 2.0]
    V = np.array([[x, y, 0.0] for x in xs for y in (0.0, 1.0)])
    F = np.array([[2 * i, 2 * i + 2, 2 * i + 3] for i in range(3)] + [[2 * i, 2 * i + 3, 2 * i + 1] for i in range(3)])
    def u_of(x, column):
        return 5 + x if column == 0 else (x if column == 1 else 1 + 3 * (x - 1))
    column = np.array([0, 1, 2, 0, 1, 2])
    uv = np.array([[u_of(V[v, 0], column[f]), V[v, 1]] for f in range(len(F)) for v in F[f]])
    # One new face, its centroid in the steep column, a corner across the seam at x = -0.1.
    V2 = np.array([[-0.1, 0.5, 0.0], [1.9, 0.1, 0.0], [1.9, 0.9, 0.0]])
    F2 = np.array([[0, 1, 2]])
    _, new_uv = tessa.transfer_attributes(V, F, V2, F2, corner_values=uv)
    # The far corners are interpolated; the one across the seam goes on from the column it crosses
    # into (u = x there), not from the steep column under the centroid (which would give -2.3).
    assert np.allclose(new_uv, [[-0.1, 0.5], [3.7, 0.1], [3.7, 0.9]], atol=1e-9), new_uv
