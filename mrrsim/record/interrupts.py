"""Hold Ctrl-C (SIGINT) back while a recording writes, so that no file is left torn mid-block."""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator


_depth = 0  # deferred_interrupt blocks open on the main thread: nested ones defer to the outermost


@contextlib.contextmanager
def deferred_interrupt() -> Iterator[None]:
    """Run the block to its end and raise ``KeyboardInterrupt`` after it if SIGINT arrived.

    A KeyboardInterrupt may otherwise land between any two bytecodes: between one run's
    recorder and the next, or between two channels of one tick. Outside the main thread, where
    Python delivers no signals, this does nothing; nested inside another, neither, so that the
    outermost block runs to its end before the interrupt is raised.
    """
    global _depth
    if threading.current_thread() is not threading.main_thread() or _depth:
        yield  # not the main thread, or inside an outer one, which raises at its end
        return
    caught: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    _depth += 1  # after the handler: from here no KeyboardInterrupt can skip the finally
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _depth -= 1
    if caught:
        raise KeyboardInterrupt
