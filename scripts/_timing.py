"""The benchmarks' timer and header (imported by the scripts here)."""

from __future__ import annotations

import os
import platform
import statistics
import time
from typing import Callable


def median_time(fn: Callable[[], object], repeats: int) -> float:
    """Median wall time of ``repeats`` calls of ``fn``, s."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def cpu_model() -> str:
    """The CPU's model name (from /proc/cpuinfo where there is one) and its core count."""
    name = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            name = next(line.split(":", 1)[1].strip() for line in info if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{name}, {os.cpu_count()} cores"


def machine() -> str:
    """One header line: the CPU and the versions the ratios depend on (Python, numpy, numba, mujoco)."""
    import mujoco
    import numba
    import numpy

    return (
        f"{cpu_model()}; Python {platform.python_version()}, numpy {numpy.__version__}, numba {numba.__version__}, "
        f"mujoco {mujoco.__version__}"
    )
