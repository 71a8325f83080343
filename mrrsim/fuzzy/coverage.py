"""The error raised where inputs fall outside what a rule base's sets cover."""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from mrrsim.fuzzy.membership import MembershipFunction


_SMALLEST_NORMAL = np.finfo(float).tiny


class CoverageError(ValueError):
    """Every lower (or upper) firing strength is zero, so an engine's denominator vanishes.

    Parameters
    ----------
    message
        What happened, naming the inputs.
    indices
        The batch indices, one tuple per offending input.
    bound
        Which firing strengths vanished, ``"lower"`` or ``"upper"``.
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


def first_uncovered(functions: Sequence[MembershipFunction], low: float, high: float) -> float | None:
    """The first point of [low, high] where every one of ``functions`` is zero, or None.

    Checked at every breakpoint inside the interval, its ends, and the midpoints between them:
    exact for piecewise-linear sets (trapezoids, triangles), whose sum is linear between
    breakpoints, so that it vanishes somewhere between two of them only if it vanishes at one.
    """
    points = np.concatenate([[low, high], *(f.breakpoints() for f in functions)])
    points = np.unique(points[(points >= low) & (points <= high)])
    points = np.sort(np.concatenate([points, 0.5 * (points[1:] + points[:-1])]))
    total = sum(np.asarray(f(points), dtype=float) for f in functions)
    bad = np.flatnonzero(total <= 0)
    return float(points[bad[0]]) if bad.size else None
