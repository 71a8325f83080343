"""Whether the loop's compiled kernels are in numba's on-disk cache: on a cold cache (the first run
after an install or an update of mrrsim, or a new ``NUMBA_CACHE_DIR``) the first tick compiles
them, about 20 s on a 2-core machine (a warm first tick loads them in under a second)."""

from __future__ import annotations

from pathlib import Path

from mrrsim.sim import kernels

#: The loop's kernels that every run compiles, whatever its controller and rate estimate.
EVERY_RUN = (kernels.within, kernels.finite, kernels.measured, kernels.actuate, kernels.gather, kernels.settled)

#: What a cold cache costs, said before the first tick.
COLD_MESSAGE = (
    "compiling mrrsim's kernels (numba, once after an install or update): the first tick takes about 20 s; "
    "later runs load them in under a second"
)


def cold_cache() -> bool:
    """Whether a kernel of :data:`EVERY_RUN` has no index in numba's cache (False where numba's cache
    cannot be read, so that nothing is said that may be wrong)."""
    for dispatcher in EVERY_RUN:
        index = getattr(getattr(getattr(dispatcher, "_cache", None), "_cache_file", None), "_index_path", None)
        if index is None:
            return False
        if not Path(index).is_file():
            return True
    return False
