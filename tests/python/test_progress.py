"""Progress, cancellation and the GIL around long native calls."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import _tessa as tessa
from meshes import EQUILATERAL, torus

# Large enough that the Hausdorff distance takes a good part of a second or more.
MESH = torus(400, 200)
REFERENCE = torus(350, 170, tube=0.48)


def long_report(**kwargs):
    return tessa.quality_report(*MESH, reference=REFERENCE, **kwargs)


def test_callable_receives_increasing_fractions_ending_at_one():
    seen = []
    report = tessa.quality_report(*torus(60, 30), reference=torus(50, 20), progress=seen.append)
    assert report["hausdorff_pct_diag"] > 0
    assert len(seen) >= 3
    assert all(isinstance(f, float) for f in seen)
    assert seen == sorted(seen)
    assert 0 <= seen[0] and seen[-1] == 1.0


def test_progress_object_callback_and_fraction():
    seen = []
    progress = tessa.Progress(lambda fraction: seen.append(fraction) or True)
    assert progress.fraction == 0.0 and not progress.cancelled
    tessa.quality_report(*EQUILATERAL, progress=progress)
    assert progress.fraction == 1.0
    assert seen[-1] == 1.0


def test_callback_returning_false_cancels():
    seen = []

    def stop_halfway(fraction):
        seen.append(fraction)
        return fraction < 0.5

    with pytest.raises(tessa.Cancelled):
        tessa.quality_report(*torus(60, 30), reference=torus(50, 20), progress=stop_halfway)
    assert seen[-1] >= 0.5 and seen[-1] < 1.0


def test_callback_returning_none_continues():
    assert tessa.quality_report(*EQUILATERAL, progress=lambda fraction: None)["faces"] == 1


def test_exception_in_callback_propagates():
    class Stop(RuntimeError):
        pass

    def fail(fraction):
        if fraction > 0.3:
            raise Stop(f"stopped at {fraction}")

    with pytest.raises(Stop, match="stopped at"):
        tessa.quality_report(*torus(60, 30), reference=torus(50, 20), progress=fail)


def test_cancelled_before_the_call():
    progress = tessa.Progress()
    progress.cancel()
    assert progress.cancelled
    with pytest.raises(tessa.Cancelled):
        tessa.quality_report(*EQUILATERAL, progress=progress)


def wait_for(condition, seconds=60.0):
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, "timed out waiting"
        time.sleep(0.001)


def test_cancel_from_another_thread():
    progress = tessa.Progress()

    def cancel_once_running():
        wait_for(lambda: progress.fraction > 0.3)
        progress.cancel()

    canceller = threading.Thread(target=cancel_once_running)
    canceller.start()
    with pytest.raises(tessa.Cancelled):
        long_report(progress=progress)
    canceller.join()
    assert progress.fraction < 1.0


def test_the_gil_is_released():
    # The main thread keeps running Python while a worker thread is inside the native call: with the
    # GIL held for the whole call it could not take a single turn.
    result = {}
    worker = threading.Thread(target=lambda: result.update(
        tessa.quality_report(*MESH, reference=REFERENCE, hausdorff_tolerance=1e-3, threads=1)))
    turns = 0
    worker.start()
    while worker.is_alive():
        turns += 1
        time.sleep(0.001)
    worker.join()
    assert result["hausdorff_pct_diag"] > 0
    assert turns >= 20, f"the main thread ran only {turns} times during the call"


def test_threads_run_native_calls_concurrently():
    results = [None, None]

    def run(i):
        results[i] = tessa.quality_report(*torus(200, 100), reference=torus(150, 80), hausdorff_tolerance=1e-3,
                                          threads=1)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] == results[1]


@pytest.mark.skipif(signal.getsignal(signal.SIGINT) is not signal.default_int_handler,
                    reason="SIGINT is not handled by Python in this process (ignored by the parent)")
def test_ctrl_c_interrupts_a_call_from_the_main_thread():
    progress = tessa.Progress()

    def interrupt_once_running():
        wait_for(lambda: progress.fraction > 0.3)
        os.kill(os.getpid(), signal.SIGINT)

    interrupter = threading.Thread(target=interrupt_once_running)
    interrupter.start()
    try:
        long_report(progress=progress)
    except KeyboardInterrupt:
        interrupter.join()
        assert progress.fraction < 1.0
        return
    interrupter.join()
    try:
        time.sleep(1.0)  # let a late signal arrive here rather than in another test
    except KeyboardInterrupt:
        pass
    pytest.fail("the native call ran to its end despite Ctrl-C")


def test_progress_argument_type():
    with pytest.raises(tessa.InputError, match="progress must be None"):
        tessa.quality_report(*EQUILATERAL, progress="fast")
    assert np.isfinite(tessa.quality_report(*EQUILATERAL, progress=None)["q_mean"])
