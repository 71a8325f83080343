"""Hold Ctrl-C (SIGINT) back while a recording writes, so that no file is left torn mid-block."""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[None]:
    """Run the block to its end and raise ``KeyboardInterrupt`` after it if SIGINT arrived.

    A KeyboardInterrupt may otherwise land between any two bytecodes: between one run's
    recorder and the next, or between two channels of one tick. Outside the main thread, where
    Python delivers no signals, this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt
