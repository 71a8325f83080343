"""The error raised where inputs fall outside what a rule base's sets cover."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


_SMALLEST_NORMAL = np.finfo(float).tiny


class CoverageError(ValueError):
    """Every lower (or upper) firing strength is zero, so an engine's denominator vanishes.

    ``indices`` holds the batch indices (one tuple per offending input) and ``bound`` says
    which firing strengths vanished, ``"lower"`` or ``"upper"``.
    """

    def __init__(self, message: str, indices: list[tuple[int, ...]], bound: str) -> None:
        super().__init__(message)
        self.indices = indices
        self.bound = bound


def require_coverage(total: NDArray[np.float64], bound: str) -> None:
    """Raise :class:`CoverageError` where the summed firing strength ``total`` is not positive.

    A total below the smallest normal float (2.2e-308) counts as zero: subnormal numbers carry
    too few digits for a centroid divided by them to mean anything.
    """
    if total.size == 0 or total.min() >= _SMALLEST_NORMAL:  # the fast path: one reduction
        return
    bad = ~(total >= _SMALLEST_NORMAL)
    if np.any(bad):
        indices = [tuple(int(i) for i in idx) for idx in np.argwhere(bad)]
        raise CoverageError(
            f"every {bound} firing strength is zero at batch index {indices[0]}"
            + (f" (and {len(indices) - 1} more)" if len(indices) > 1 else "")
            + f": the input lies outside the coverage of the rule base's {bound} membership functions",
            indices,
            bound,
        )
