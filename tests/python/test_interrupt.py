# Ctrl-C during a render: SIGINT to this process (as a terminal or Jupyter's interrupt sends it)
# while render() waits in the main thread. The render must stop within a second through the
# renderer's cancel flag, raise KeyboardInterrupt, and leave no thread of its own behind.
import os
import signal
import threading
import time

import pytest

import glyphtrace
from conftest import EXAMPLES, swirl


def tasks():
    return len(os.listdir("/proc/self/task"))


def settled_tasks(at_most=None):
    """The thread count once it stops changing (or falls to `at_most`), within 3 s: a render
    leaves a short-lived thread of the libraries' behind (it ends within a second), which is
    not the steady state."""
    count = tasks()
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline:
        if at_most is not None and count <= at_most:
            break
        time.sleep(0.25)
        now = tasks()
        if at_most is None and now == count:
            break
        count = now
    return count


def test_sigint_stops_the_render_within_a_second(small_scene):
    # The quake figure at full size: minutes of work on a few cores.
    long = glyphtrace.Scene.load(EXAMPLES / "quake.toml")
    # A finished render first: the tracer's thread pool (oneTBB) stays up between renders, so
    # the count after it is the steady state that an interrupted render must return to.
    small_scene.set_grid(swirl())
    glyphtrace.render(small_scene, progress=False)
    python_threads, os_threads = threading.active_count(), settled_tasks()

    started = []
    sent = []

    def progress(done, total):
        started.append(done)

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    def arm():  # once tiles are being rendered, so the cancel flag is what stops it
        while not started:
            time.sleep(0.02)
        time.sleep(0.3)
        interrupt()
    timer = threading.Thread(target=arm)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        glyphtrace.render(long, progress=progress)
    stopped = time.monotonic()
    timer.join()
    assert sent, "the render ended before the interrupt"
    assert stopped - sent[0] < 1.0, "took %.2f s to stop" % (stopped - sent[0])
    assert threading.active_count() == python_threads
    assert settled_tasks(at_most=os_threads) <= os_threads, "a thread was left behind"
    # Nothing is left half-done: the next render works and is the same as before.
    a = glyphtrace.render(small_scene, progress=False)
    b = glyphtrace.render(small_scene, progress=False)
    assert (a.rgb == b.rgb).all()
