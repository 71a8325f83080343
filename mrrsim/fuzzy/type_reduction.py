"""Type reduction of IT2 TSK systems: exact Karnik–Mendel, EKM and EIASC (Sec. 2.2, (2.15)).

The type-reduced set is [y_l, y_r] with

- y_r = max over f ∈ [f̲, f̄] of Σfⁱyⁱ_r / Σfⁱ, reached when, with the yⁱ_r sorted ascending,
  rules 1..R take f̲ and rules R+1..M take f̄;
- y_l = min of the same with the yⁱ_l, reached when rules 1..L take f̄ and L+1..M take f̲.

``R`` and ``L`` are the switch points, 1 ≤ R, L ≤ M − 1 as in Sec. 2.2 step 3 (1 for M = 1).
Because every engine here needs Σf̲ > 0 (it raises
:class:`~mrrsim.fuzzy.coverage.CoverageError` otherwise), every switch configuration has a
positive denominator, and the optimum over all 2^M corners is attained at one of these M − 1
switch points. All three algorithms share the centroids at the switch points, computed for
every k at once from prefix sums over the first choice and suffix sums over the second (no
running difference, so no cancellation when f̲ ≪ f̄). They differ only in how they pick k:
exact KM takes the extreme over every k; EKM (Wu & Mendel, 2009) iterates from its initial
guess to the bracket y_k ≤ y ≤ y_{k+1}; EIASC (Wu & Nie, 2011) stops at the first k that
satisfies its stopping rule.
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mrrsim.fuzzy.coverage import require_coverage
from mrrsim.fuzzy.membership import FloatArray

IntArray = NDArray[np.intp]

#: Switch points whose centroids differ by less than this many ulps of max|yⁱ| count as tied.
_TIE_ULPS = 16.0


class TypeReduced(NamedTuple):
    """The type-reduced interval [y_left, y_right] and its switch points L and R."""

    y_left: FloatArray
    y_right: FloatArray
    switch_left: IntArray
    switch_right: IntArray

    @property
    def y(self) -> FloatArray:
        """The defuzzified output (y_l + y_r)/2, (2.22)."""
        return 0.5 * (self.y_left + self.y_right)


class _Sorted(NamedTuple):
    """Rules sorted by one end point, and the centroid at every switch point."""

    y: FloatArray  # (..., M), ascending
    centroids: FloatArray  # (..., K): switch points k = 1..K, K = max(M − 1, 1)


def _suffix_sums(a: FloatArray) -> FloatArray:
    """Σ_{i ≥ j} aⁱ for j = 0..M (0 at j = M), summed from the end so that no difference cancels."""
    s = np.cumsum(a[..., ::-1], axis=-1)[..., ::-1]
    return np.concatenate([s, np.zeros(s.shape[:-1] + (1,))], axis=-1)


def _sort_and_switch(y: FloatArray, f_lower: FloatArray, f_upper: FloatArray, first_upper: bool) -> _Sorted:
    """Sort rules by ``y``; centroid with rules 1..k at f̄ (``first_upper``) or f̲, the rest at the other."""
    order = np.argsort(y, axis=-1, kind="stable")
    ys = np.take_along_axis(y, order, axis=-1)
    lo = np.take_along_axis(f_lower, order, axis=-1)
    up = np.take_along_axis(f_upper, order, axis=-1)
    first, second = (up, lo) if first_upper else (lo, up)
    k_max = max(ys.shape[-1] - 1, 1)
    num = np.cumsum(first * ys, axis=-1)[..., :k_max] + _suffix_sums(second * ys)[..., 1 : k_max + 1]
    den = np.cumsum(first, axis=-1)[..., :k_max] + _suffix_sums(second)[..., 1 : k_max + 1]
    return _Sorted(ys, num / den)


def _prepare(
    f_lower: ArrayLike, f_upper: ArrayLike, y_left: ArrayLike, y_right: ArrayLike | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    arrays = [np.asarray(v, dtype=float) for v in (f_lower, f_upper, y_left, y_left if y_right is None else y_right)]
    fl, fu, yl, yr = np.broadcast_arrays(*arrays)
    if np.any(fl < 0) or np.any(fl > fu):
        raise ValueError("firing strengths must satisfy 0 <= f_lower <= f_upper")
    if np.any(yl > yr):
        raise ValueError("interval consequents must satisfy y_left <= y_right")
    require_coverage(fl.sum(axis=-1), "lower")
    return fl, fu, yl, yr


def _reduce(
    f_lower: ArrayLike,
    f_upper: ArrayLike,
    y_left: ArrayLike,
    y_right: ArrayLike | None,
    pick: Callable[[_Sorted, bool], tuple[FloatArray, IntArray]],
) -> TypeReduced:
    fl, fu, yl, yr = _prepare(f_lower, f_upper, y_left, y_right)
    left = pick(_sort_and_switch(yl, fl, fu, True), False)
    right = pick(_sort_and_switch(yr, fl, fu, False), True)
    return TypeReduced(left[0], right[0], left[1], right[1])


def _exact(s: _Sorted, maximise: bool) -> tuple[FloatArray, IntArray]:
    """The extreme over every switch point; among (rounding-level) ties the smallest k."""
    c = s.centroids
    tol = _TIE_ULPS * np.finfo(float).eps * np.abs(s.y).max(axis=-1, keepdims=True)
    if maximise:
        best = c.max(axis=-1, keepdims=True)
        hit = c >= best - tol
    else:
        best = c.min(axis=-1, keepdims=True)
        hit = c <= best + tol
    return best[..., 0], np.argmax(hit, axis=-1) + 1


def _ekm(s: _Sorted, maximise: bool) -> tuple[FloatArray, IntArray]:
    """EKM: start at k = round(M/1.7) for y_r or round(M/2.4) for y_l, then move k to the
    bracket y_k ≤ y ≤ y_{k+1} of the current centroid until the centroid stops improving.

    In exact arithmetic every KM step improves the centroid until the bracket holds. In
    floating point a centroid can round onto a tied yᵏ, where two brackets hold; both are
    tried and a move is taken only if it improves the centroid, so k cannot cycle or stall
    on the wrong side of a tie. A centroid can also round just past a yᵏ it equals in exact
    arithmetic (a near-tie), so that the bracket it gives is the current k on the wrong side;
    since the centroid is unimodal in k, k then steps to a neighbour while that improves it.
    """
    m = s.y.shape[-1]
    k_max = s.centroids.shape[-1]
    k = np.full(s.y.shape[:-1] + (1,), int(np.clip(round(m / (1.7 if maximise else 2.4)), 1, k_max)))
    y = np.take_along_axis(s.centroids, k - 1, axis=-1)
    for _ in range(m):
        brackets = np.clip(np.stack([(s.y < y).sum(-1), (s.y <= y).sum(-1)], axis=-1), 1, k_max)
        values = np.take_along_axis(s.centroids, brackets - 1, axis=-1)
        pick = np.argmax(values, -1) if maximise else np.argmin(values, -1)
        k_new = np.take_along_axis(brackets, pick[..., None], -1)
        y_new = np.take_along_axis(values, pick[..., None], -1)
        better = y_new > y if maximise else y_new < y
        if not better.any():
            break
        k, y = np.where(better, k_new, k), np.where(better, y_new, y)
    for _ in range(m):
        moved = False
        for step in (-1, 1):
            k_new = np.clip(k + step, 1, k_max)
            y_new = np.take_along_axis(s.centroids, k_new - 1, axis=-1)
            better = y_new > y if maximise else y_new < y
            if better.any():
                k, y, moved = np.where(better, k_new, k), np.where(better, y_new, y), True
        if not moved:
            break
    return y[..., 0], k[..., 0]


def _eiasc(s: _Sorted, maximise: bool) -> tuple[FloatArray, IntArray]:
    """EIASC: for y_l raise L from 1 until y_l ≤ y_{L+1}; for y_r lower R from M − 1 until y_r ≥ y_R."""
    c = s.centroids
    k_max = c.shape[-1]
    if maximise:
        stop = c >= s.y[..., :k_max]
        stop[..., 0] = True  # y_r ≥ y_1 always holds; guard against rounding
        k = k_max - np.argmax(stop[..., ::-1], axis=-1)
    else:
        stop = c <= s.y[..., 1 : k_max + 1] if s.y.shape[-1] > 1 else np.ones_like(c, dtype=bool)
        stop[..., -1] = True  # y_l ≤ y_M always holds
        k = np.argmax(stop, axis=-1) + 1
    return np.take_along_axis(c, (k - 1)[..., None], axis=-1)[..., 0], k


def karnik_mendel(
    f_lower: ArrayLike, f_upper: ArrayLike, y_left: ArrayLike, y_right: ArrayLike | None = None
) -> TypeReduced:
    """Exact KM type reduction (Sec. 2.2): every switch point evaluated at once.

    ``y_left``/``y_right`` are the rules' consequent end points (pass only ``y_left`` for crisp
    consequents). Among switch points whose centroids tie to rounding, the smallest is reported.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y_left
        The rules' outputs, or their left end points for interval consequents, (..., M).
    y_right
        Their right end points; None: crisp consequents (``y_left``).
    """
    return _reduce(f_lower, f_upper, y_left, y_right, _exact)


def enhanced_karnik_mendel(
    f_lower: ArrayLike, f_upper: ArrayLike, y_left: ArrayLike, y_right: ArrayLike | None = None
) -> TypeReduced:
    """EKM type reduction (Wu & Mendel, 2009); same result as :func:`karnik_mendel`.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y_left
        The rules' outputs, or their left end points for interval consequents, (..., M).
    y_right
        Their right end points; None: crisp consequents (``y_left``).
    """
    return _reduce(f_lower, f_upper, y_left, y_right, _ekm)


def eiasc(f_lower: ArrayLike, f_upper: ArrayLike, y_left: ArrayLike, y_right: ArrayLike | None = None) -> TypeReduced:
    """EIASC type reduction (Wu & Nie, 2011); same result as :func:`karnik_mendel`.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y_left
        The rules' outputs, or their left end points for interval consequents, (..., M).
    y_right
        Their right end points; None: crisp consequents (``y_left``).
    """
    return _reduce(f_lower, f_upper, y_left, y_right, _eiasc)
