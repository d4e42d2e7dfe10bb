"""What the binding tests share."""
import threading

import pytest


def _ticks_while(work):
    """Runs work() on a thread and counts how often this (main) thread gets to run meanwhile,
    about once a millisecond when the worker does not hold the GIL. Returns (result, ticks)."""
    done, results = threading.Event(), []

    def run():
        try:
            results.append(work())
        finally:
            done.set()

    worker = threading.Thread(target=run)
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # runs only while the worker does not hold the GIL
        done.wait(0.001)
    worker.join()
    return (results[0] if results else None), ticks


@pytest.fixture
def ticks_while():
    return _ticks_while
