"""Long calls release the GIL: python in another thread runs while the engine works."""

import threading
import time

import pushtamp


def test_python_runs_beside_a_long_engine_call():
    window = {}

    def work():
        window["start"] = time.monotonic()
        pushtamp.generate("dropped", 6, 1)  # physics: about 0.7 s here
        window["end"] = time.monotonic()

    worker = threading.Thread(target=work)
    beats = []
    worker.start()
    while worker.is_alive():
        beats.append(time.monotonic())
        time.sleep(0.002)
    worker.join()
    span = window["end"] - window["start"]
    assert span > 0.05, f"the call took {span:.3f} s: too short to tell"
    # with the gil held for the whole call no python would run inside it; beats inside its
    # middle half show that it was released
    inner = [t for t in beats if window["start"] + span / 4 < t < window["end"] - span / 4]
    assert len(inner) >= 5, f"{len(inner)} beats of python inside a {span:.3f} s engine call"
