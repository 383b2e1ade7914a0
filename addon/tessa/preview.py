"""A live preview of a running job in the 3D viewports: the edges of objects placed by 4×4
matrices, drawn over the scene by a draw handler, so that the scene itself never changes.

The worker thread hands in layouts with ``show`` (thread-safe); the main thread draws the latest.
The job runner starts the preview when a job runs in the window (``inputs.preview``), redraws the
viewports when the layout changes and stops it when the job ends; in background mode it is never
started and ``show`` only keeps the last layout.
"""

import threading

import bpy
import numpy as np

COLOR = (1.0, 0.55, 0.1, 1.0)


def mesh_edges(F):
    """(e, 2) vertex pairs: the distinct edges of the triangles F."""
    pairs = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(pairs, axis=0)


class InstancePreview:
    """Edges of copies of `meshes` ((V, F) pairs, object space) placed by a layout's matrices, then
    by `world` (4×4: the base's matrix_world)."""

    def __init__(self, meshes, world):
        # Each mesh's edges as a (2e, 4) array of homogeneous endpoints.
        self._segments = []
        for V, F in meshes:
            endpoints = np.asarray(V, dtype=np.float64)[mesh_edges(F)].reshape(-1, 3)
            self._segments.append(np.c_[endpoints, np.ones(len(endpoints))])
        self._world = np.asarray(world, dtype=np.float64)
        self._lock = threading.Lock()
        self._layout = None
        self._changed = False
        self._handle = None
        self._batch = None
        self._drawn = None  # the layout in the batch
        self._shader = None

    def show(self, layout):
        """Worker thread: the layout to draw next (a dict with sources and matrices)."""
        with self._lock:
            self._layout = (np.array(layout["sources"]), np.array(layout["matrices"]))
            self._changed = True

    def take_change(self):
        """Whether a new layout came in since the last call."""
        with self._lock:
            changed, self._changed = self._changed, False
        return changed

    def latest(self):
        with self._lock:
            return self._layout

    def positions(self, layout):
        """(2k, 3) float32 world positions of the endpoints of every edge of a layout."""
        sources, matrices = layout
        parts = []
        for source, segments in enumerate(self._segments):
            placed = self._world @ matrices[sources == source]  # (n, 4, 4)
            parts.append(np.einsum("nij,ej->nei", placed[:, :3], segments).reshape(-1, 3))
        return np.concatenate(parts).astype(np.float32)

    def start(self):
        import gpu  # drawing needs Blender's window: not imported in background mode

        self._shader = gpu.shader.from_builtin("UNIFORM_COLOR")
        self._handle = bpy.types.SpaceView3D.draw_handler_add(self._draw, (), "WINDOW", "POST_VIEW")

    def stop(self):
        if self._handle is not None:
            bpy.types.SpaceView3D.draw_handler_remove(self._handle, "WINDOW")
            self._handle = None
            self._batch = self._drawn = None

    @property
    def drawing(self):
        return self._handle is not None

    def _draw(self):
        from gpu_extras.batch import batch_for_shader

        layout = self.latest()
        if layout is None:
            return
        if layout is not self._drawn:
            self._batch = batch_for_shader(self._shader, "LINES", {"pos": self.positions(layout)})
            self._drawn = layout
        self._shader.bind()
        self._shader.uniform_float("color", COLOR)
        self._batch.draw(self._shader)
