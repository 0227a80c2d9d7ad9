"""Long calls release the GIL: another Python thread keeps running while they work."""

import threading
import time

import epobvh

BIG = "builtin:room?tris=200000&seed=1"


def ticks_during(work):
    """How often this thread woke up while `work` ran in another thread, and how long it ran."""
    done = threading.Event()
    thread = threading.Thread(target=lambda: (work(), done.set()))
    start = time.perf_counter()
    thread.start()
    ticks = 0
    while not done.is_set():
        time.sleep(0.001)
        ticks += 1
    thread.join()
    return ticks, time.perf_counter() - start


def test_build_and_trace_release_the_gil():
    scene = epobvh.load_scene(BIG)
    tree = epobvh.build(scene, "sah", threads=1)
    for work in (lambda: epobvh.build(scene, "sah", threads=1),
                 lambda: epobvh.trace(scene, tree, "diffuse:400000", threads=1)):
        ticks, seconds = ticks_during(work)
        # Held, the GIL would let this thread wake a few times at most, before and after the call.
        if seconds > 0.1:
            assert ticks >= 10, (ticks, seconds)
