"""Long calls release the GIL: python in another thread runs while the engine works."""

import threading
import time

import pushtamp


def test_python_runs_beside_long_engine_calls():
    windows = []

    def work():
        # dropped scenes (physics) until 0.3 s were spent inside the engine
        seed = 1
        while sum(b - a for a, b in windows) < 0.3:
            start = time.monotonic()
            pushtamp.generate("dropped", 6, seed)
            windows.append((start, time.monotonic()))
            seed += 1

    worker = threading.Thread(target=work)
    beats = []
    worker.start()
    while worker.is_alive():
        beats.append(time.monotonic())
        time.sleep(0.002)
    worker.join()
    # with the gil held through a call no python would run inside it; beats inside the calls'
    # middle halves show that it was released
    inside = [t for t in beats
              if any(a + (b - a) / 4 < t < b - (b - a) / 4 for a, b in windows)]
    spent = sum(b - a for a, b in windows)
    assert len(inside) >= 5, f"{len(inside)} beats of python inside {len(windows)} engine calls of {spent:.3f} s"
