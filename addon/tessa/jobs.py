"""The one job runner behind every Tessa operator.

A Tessa operator is a ``JobOperator`` that provides three parts; the runner does the rest::

    class TESSA_OT_remesh_isotropic(jobs.JobOperator, bpy.types.Operator):
        \"\"\"Remesh the active mesh with near-equilateral triangles\"\"\"
        bl_idname = "tessa.remesh_isotropic"
        bl_label = "Isotropic Remesh"
        bl_options = {'REGISTER', 'UNDO'}
        job_label = "Remeshing"           # status bar text while it runs

        target_edge: FloatProperty(...)   # operator properties as usual

        def gather(self, context):
            # Main thread. Read the scene into plain data: numpy arrays, numbers, strings and the
            # *names* of the objects to change. Raise tessa.InputError for unusable input.
            obj = context.active_object
            mesh = meshio.read_triangles(obj, context.evaluated_depsgraph_get())
            return {"object": obj.name, "V": mesh.V, "F": mesh.F, "edge": self.target_edge}

        @staticmethod
        def compute(inputs, progress):
            # Worker thread: numpy in, numpy out. No bpy and no self here; pass progress= to _tessa,
            # which releases the GIL, reports the fraction done and raises tessa.Cancelled.
            return native.module().remesh_isotropic(inputs["V"], inputs["F"],
                                                    target_edge=inputs["edge"], progress=progress)

        def apply(self, context, inputs, result):
            # Main thread, only after compute succeeded and was not cancelled: change the scene.
            # Check everything that can fail first, then write (a new object, or new mesh data
            # swapped in), so that an error never leaves a half-written mesh behind.
            ...

What the runner guarantees:

- ``invoke`` (buttons, menus, F3) runs compute on a worker thread with a ``_tessa.Progress``,
  shows the progress in the status bar and at the cursor, keeps viewport navigation live, and
  cancels on Esc: the operator then returns CANCELLED and apply never runs, so the scene is as it
  was. When compute finishes, apply runs on the main thread and the operator returns FINISHED:
  with bl_options {'REGISTER', 'UNDO'} that is one undo step.
- ``execute`` (scripts, the redo panel, and everything in background mode) runs the same three
  parts synchronously and returns FINISHED, so scripts can chain operators.
- ``tessa.InputError`` from any part is reported with ``self.report({'ERROR'}, ...)`` and the
  operator returns CANCELLED; so do unexpected exceptions (with the traceback on the console).
  A script calling ``bpy.ops.tessa.*`` gets such an error as a RuntimeError with the message
  (bpy.ops turns ERROR reports into exceptions).
- When the native module did not load, every operator reports why (native.problem) and cancels.
- When the inputs carry a ``preview`` (a preview.InstancePreview that compute feeds with
  intermediate layouts), invoke draws it in the viewports while the job runs and removes it when
  the job ends, whatever the outcome.

Operators live in operators/<name>.py and are listed in operators/__init__.py; their panels in
panels/. Tests replace ``JobOperator.new_progress`` to cancel a job at a chosen point.
"""

import threading
import traceback

import bpy

from . import native

# Events that keep the viewport navigable while a job runs; everything else waits for the job.
_NAVIGATION_EVENTS = {
    "MOUSEMOVE", "INBETWEEN_MOUSEMOVE", "MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE",
    "WHEELINMOUSE", "WHEELOUTMOUSE", "TRACKPADPAN", "TRACKPADZOOM", "MOUSEROTATE", "MOUSESMARTZOOM",
}


class Job:
    """compute(inputs, progress), run on a worker thread (start) or on the caller's (run), with its
    outcome kept for the main thread: result, or error (the exception that ended it)."""

    def __init__(self, compute, inputs, progress):
        self.inputs = inputs
        self.progress = progress
        self.result = None
        self.error = None
        self._compute = compute
        self._finished = threading.Event()
        self._thread = None

    def run(self):
        try:
            self.result = self._compute(self.inputs, self.progress)
        except Exception as error:  # handed to the main thread, which reports it
            self.error = error
        finally:
            self._finished.set()

    def start(self):
        self._thread = threading.Thread(target=self.run, name="tessa-job", daemon=True)
        self._thread.start()

    @property
    def done(self):
        return self._finished.is_set()

    @property
    def cancelled(self):
        return self.progress.cancelled or isinstance(self.error, native.Cancelled)

    def cancel(self):
        """Asks compute to stop (thread-safe); it raises tessa.Cancelled at its next check."""
        self.progress.cancel()

    def wait(self, timeout=None):
        """Blocks until compute has ended; returns whether it has."""
        return self._finished.wait(timeout)


class JobOperator:
    """Mixin for operators whose work runs in a Job; see the module documentation."""

    job_label = "Working"
    # What poll asks for when the active object is not a mesh.
    select_message = "Select a mesh object"

    @classmethod
    def poll(cls, context):
        """Every Tessa operator works on the active mesh object, in Object Mode."""
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            cls.poll_message_set(cls.select_message)
            return False
        if obj.mode != "OBJECT":
            cls.poll_message_set("Switch to Object Mode")
            return False
        return True

    def gather(self, context):
        raise NotImplementedError

    @staticmethod
    def compute(inputs, progress):
        raise NotImplementedError

    def apply(self, context, inputs, result):
        raise NotImplementedError

    @staticmethod
    def new_progress():
        """The Progress handed to compute."""
        return native.module().Progress()

    def execute(self, context):
        job = self._new_job(context)
        if job is None:
            return {"CANCELLED"}
        job.run()
        return self._finish(context, job)

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        job = self._new_job(context)
        if job is None:
            return {"CANCELLED"}
        self._job = job
        window_manager = context.window_manager
        self._timer = window_manager.event_timer_add(0.1, window=context.window)
        window_manager.modal_handler_add(self)
        window_manager.progress_begin(0.0, 1.0)
        self._show_status(context)
        self._preview = getattr(job.inputs, "preview", None)
        if self._preview is not None:
            self._preview.start()
        job.start()
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC" and event.value == "PRESS":
            job.cancel()
        if job.done:
            self._end_modal(context)
            return self._finish(context, job)
        if event.type == "TIMER":
            context.window_manager.progress_update(job.progress.fraction)
            self._show_status(context)
            if self._preview is not None and self._preview.take_change():
                _redraw_viewports(context)
        if event.type in _NAVIGATION_EVENTS or event.type.startswith("NDOF_"):
            return {"PASS_THROUGH"}
        return {"RUNNING_MODAL"}

    def cancel(self, context):
        # Blender ends the operator (a file is loaded, the window closes): stop the work first.
        self._job.cancel()
        self._job.wait()
        self._end_modal(context)

    def _new_job(self, context):
        if native.problem:
            self.report({"ERROR"}, native.problem)
            return None
        try:
            inputs = self.gather(context)
        except native.InputError as error:
            self.report({"ERROR"}, "%s: %s" % (self.bl_label, error))
            return None
        # Looked up here, on the main thread: the worker never touches the operator.
        return Job(type(self).compute, inputs, self.new_progress())

    def _finish(self, context, job):
        if job.cancelled:
            self.report({"WARNING"}, "%s cancelled; nothing was changed" % self.bl_label)
            return {"CANCELLED"}
        if job.error is not None:
            return self._report_error(job.error)
        try:
            self.apply(context, job.inputs, job.result)
        except Exception as error:
            return self._report_error(error)
        return {"FINISHED"}

    def _report_error(self, error):
        if isinstance(error, native.InputError):
            self.report({"ERROR"}, "%s: %s" % (self.bl_label, error))
        else:
            traceback.print_exception(type(error), error, error.__traceback__)
            self.report({"ERROR"}, "%s failed: %s: %s (details on the console)"
                        % (self.bl_label, type(error).__name__, error))
        return {"CANCELLED"}

    def _show_status(self, context):
        job = self._job
        if job.progress.cancelled:
            text = "%s: cancelling..." % self.job_label
        else:
            text = "%s: %d%%   (Esc to cancel)" % (self.job_label, round(100 * job.progress.fraction))
        context.workspace.status_text_set(text)

    def _end_modal(self, context):
        window_manager = context.window_manager
        window_manager.event_timer_remove(self._timer)
        window_manager.progress_end()
        context.workspace.status_text_set(None)
        if self._preview is not None:
            self._preview.stop()
            _redraw_viewports(context)


def _redraw_viewports(context):
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()
