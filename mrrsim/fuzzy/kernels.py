"""Compiled (numba) kernels of the fuzzy core for one input at a time: every membership function
class, firing, and every inference engine of :data:`~mrrsim.fuzzy.engines.ENGINES`.

They are what a controller tick evaluates (:mod:`mrrsim.control.kernels`), where NumPy's cost per
call on arrays of nine rules would be most of the work; the batched NumPy functions of this
package remain the library's API for large batches. Each kernel follows its NumPy counterpart
operation for operation, so that the two agree to rounding (the tests hold them to 1e-12
relative, and the KM family to the same brute-force oracles as the NumPy engines):

- every membership function of :mod:`~mrrsim.fuzzy.membership` (:func:`membership`, by the class's
  ``kernel_code``);

- the closed forms' weights φ of (3.25)–(3.29) and of the T1 average (2.3), :mod:`~mrrsim.fuzzy.closed_form`;
- exact KM, EKM and EIASC (Sec. 2.2), :mod:`~mrrsim.fuzzy.type_reduction`: the rules sorted
  (stably) by their end points, the centroid at every switch point from prefix and suffix sums,
  and each algorithm's pick of the switch point;
- the Wu–Mendel bounds (3.5)–(3.9), :mod:`~mrrsim.fuzzy.wu_mendel`.

Each engine's entry in :data:`~mrrsim.fuzzy.engines.ENGINES` names its kernel: an integer code and
how its parameters become the two (p, p′) the kernels take. Numba compiles on first use and
caches the machine code beside this file.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mrrsim.fuzzy.engines import EIASC, EKM, KM, T1, TSK1, TSK4, WU_MENDEL  # noqa: F401  (EIASC: the else branches)
from mrrsim.fuzzy.membership import (
    Gaussian,
    GaussianFarthestMean,
    GaussianPlateau,
    GeneralizedBell,
    SectorWeight,
    Trapezoidal,
    VShape,
)

TRAPEZOID, GAUSSIAN, PLATEAU, FARTHEST = (
    c.kernel_code for c in (Trapezoidal, Gaussian, GaussianPlateau, GaussianFarthestMean)
)
BELL, V_SHAPE, SECTOR = (c.kernel_code for c in (GeneralizedBell, VShape, SectorWeight))

_TINY = np.finfo(float).tiny
_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def trapezoid(x: float, inv_rise: float, rise_offset: float, inv_fall: float, fall_offset: float, height: float):
    """A trapezoid's membership at x from its edges, as :class:`~mrrsim.fuzzy.membership.Trapezoidal`:
    h·clip(min(x/(b − a) − a/(b − a), d/(d − c) − x/(d − c)), 0, 1)."""
    rise = x * inv_rise + rise_offset
    fall = fall_offset - x * inv_fall
    mu = min(rise, fall)
    mu = max(min(mu, 1.0), 0.0)
    return mu if height == 1.0 else height * mu


@_jit
def membership(x: float, code: int, p, at: int) -> float:
    """μ(x) of one set from its code and parameters ``p[at:]`` (:meth:`~mrrsim.fuzzy.membership.MembershipFunction.kernel_parameters`),
    each formula as its class evaluates it."""
    if code == TRAPEZOID:
        return trapezoid(x, p[at], p[at + 1], p[at + 2], p[at + 3], p[at + 4])
    if code == GAUSSIAN or code == PLATEAU or code == FARTHEST:
        if code == GAUSSIAN:
            distance, sigma, height = x - p[at], p[at + 1], p[at + 2]
        else:
            left, right, sigma, height = p[at], p[at + 1], p[at + 2], p[at + 3]
            if code == PLATEAU:
                distance = min(x - left, 0.0) + max(x - right, 0.0)
            else:
                distance = x - right if x < 0.5 * (left + right) else x - left
        z = distance / sigma
        return height * math.exp(-0.5 * z * z)
    if code == BELL:
        z = abs((x - p[at + 2]) / p[at])
        return p[at + 3] / (1.0 + z ** (2.0 * p[at + 1]))
    if code == V_SHAPE:
        return p[at + 2] * min(1.0, abs(x - p[at]) / p[at + 1])
    inner, outer, corner, low, high = p[at], p[at + 1], p[at + 2], p[at + 3], p[at + 4]
    shift, complement, height = p[at + 5], p[at + 6], p[at + 7]
    r = abs(x)
    g = outer * x + np.sign(x) * (inner - outer) * corner if r >= corner else inner * x
    ratio = inner if r < 1e-12 else g / x
    m = (high - ratio) / (high - low)
    mu = min(max(min(max(m, 0.0), 1.0) + shift, 0.0), 1.0)
    return height * (1.0 - mu if complement == 1 else mu)


@_jit
def covered(f_lower) -> bool:
    """Whether Σf̲ is a normal positive number (:func:`~mrrsim.fuzzy.coverage.require_coverage`)."""
    return f_lower.sum() >= _TINY


@_jit
def weights(code: int, f_lower, f_upper, p: float, q: float, phi) -> None:
    """φ of a linear engine into ``phi`` (M,): y = Σφⁱyⁱ, (2.3), (3.25), (3.28), (3.29)."""
    s_lo, s_up = f_lower.sum(), f_upper.sum()
    for i in range(phi.size):
        if code == T1:
            phi[i] = f_lower[i] / s_lo
        elif code == TSK1:
            phi[i] = (f_lower[i] + f_upper[i]) / (s_lo + s_up)
        elif code == TSK4:
            phi[i] = (p * f_lower[i] + q * f_upper[i]) / (p * s_lo + q * s_up)
        else:  # TSK5: m·w̲ⁱ + n·w̄ⁱ
            phi[i] = (f_lower[i] / s_lo) * p + (f_upper[i] / s_up) * q


@_jit
def _sorted_by(y, order) -> None:
    """Stable insertion sort of the indices 0 … M−1 by y, into ``order``."""
    for i in range(y.size):
        order[i] = i
    for i in range(1, y.size):
        k = order[i]
        j = i - 1
        while j >= 0 and y[order[j]] > y[k]:
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = k


@_jit
def _centroids(y, f_lower, f_upper, first_upper: bool, order, ys, centroids) -> None:
    """Rules sorted by y into ``ys``; the centroid at every switch point k = 1 … K with rules 1 … k
    at f̄ (``first_upper``) or f̲ and the rest at the other, from prefix and suffix sums."""
    m = y.size
    k_max = centroids.size
    _sorted_by(y, order)
    num_prefix = den_prefix = 0.0
    num_suffix = np.empty(m + 1)
    den_suffix = np.empty(m + 1)
    num_suffix[m] = den_suffix[m] = 0.0
    acc_num = acc_den = 0.0
    for j in range(m - 1, -1, -1):  # suffix sums from the end, as np.cumsum over the reversed rules
        i = order[j]
        second = f_lower[i] if first_upper else f_upper[i]
        acc_num += second * y[i]
        acc_den += second
        num_suffix[j], den_suffix[j] = acc_num, acc_den
    for j in range(m):
        ys[j] = y[order[j]]
    for k in range(k_max):
        i = order[k]
        first = f_upper[i] if first_upper else f_lower[i]
        num_prefix += first * y[i]
        den_prefix += first
        centroids[k] = (num_prefix + num_suffix[k + 1]) / (den_prefix + den_suffix[k + 1])


@_jit
def _exact(ys, centroids, maximise: bool) -> float:
    best = centroids[0]
    for k in range(1, centroids.size):
        if (centroids[k] > best) if maximise else (centroids[k] < best):
            best = centroids[k]
    return best


@_jit
def _ekm(ys, centroids, maximise: bool) -> float:
    """EKM from k = round(M/1.7) (y_r) or round(M/2.4) (y_l), moving to the better bracket
    y_k ≤ y ≤ y_{k+1} while the centroid improves, then to a better neighbour after a near-tie
    (type_reduction._ekm)."""
    m = ys.size
    k_max = centroids.size
    k = int(np.round(m / (1.7 if maximise else 2.4)))
    k = min(max(k, 1), k_max)
    y = centroids[k - 1]
    for _ in range(m):
        below = at_or_below = 0
        for i in range(m):
            below += ys[i] < y
            at_or_below += ys[i] <= y
        b0, b1 = min(max(below, 1), k_max), min(max(at_or_below, 1), k_max)
        v0, v1 = centroids[b0 - 1], centroids[b1 - 1]
        if maximise:
            k_new, y_new = (b1, v1) if v1 > v0 else (b0, v0)
            better = y_new > y
        else:
            k_new, y_new = (b1, v1) if v1 < v0 else (b0, v0)
            better = y_new < y
        if not better:
            break
        k, y = k_new, y_new
    for _ in range(m):  # a near-tie: step to a neighbouring switch point while it improves (type_reduction._ekm)
        moved = False
        for step in (-1, 1):
            k_new = min(max(k + step, 1), k_max)
            y_new = centroids[k_new - 1]
            if (y_new > y) if maximise else (y_new < y):
                k, y, moved = k_new, y_new, True
        if not moved:
            break
    return y


@_jit
def _eiasc(ys, centroids, maximise: bool) -> float:
    """EIASC: y_l at the first L with y_l ≤ y_{L+1}; y_r at the last R with y_r ≥ y_R (type_reduction._eiasc)."""
    k_max = centroids.size
    if maximise:
        for k in range(k_max, 0, -1):
            if k == 1 or centroids[k - 1] >= ys[k - 1]:
                return centroids[k - 1]
    for k in range(1, k_max + 1):
        if k == k_max or ys.size == 1 or centroids[k - 1] <= ys[k]:
            return centroids[k - 1]
    return centroids[k_max - 1]


@_jit
def interval(code: int, f_lower, f_upper, y_left, y_right, out) -> None:
    """The type-reduced [y_l, y_r] of exact KM, EKM or EIASC into out[0], out[1] (Sec. 2.2)."""
    m = y_left.size
    k_max = max(m - 1, 1)
    order = np.empty(m, dtype=np.intp)
    ys = np.empty(m)
    centroids = np.empty(k_max)
    for side in range(2):
        maximise = side == 1
        _centroids(y_right if maximise else y_left, f_lower, f_upper, not maximise, order, ys, centroids)
        if code == KM:
            out[side] = _exact(ys, centroids, maximise)
        elif code == EKM:
            out[side] = _ekm(ys, centroids, maximise)
        else:
            out[side] = _eiasc(ys, centroids, maximise)


@_jit
def _correction(p: float, q: float) -> float:
    total = p + q
    return p * (q / total) if total > 0 else 0.0


@_jit
def _weighted(f, y, pivot: float, sign: float) -> float:
    """Σfⁱ·sign·(yⁱ − pivot): Σfⁱyⁱ for pivot 0 and sign 1, the spreads a, b, c, d of (3.7)–(3.8) otherwise."""
    total = 0.0
    for i in range(f.size):
        total += f[i] * (sign * (y[i] - pivot))
    return total


@_jit
def uncertainty_bounds(f_lower, f_upper, y_left, y_right, out) -> None:
    """Wu–Mendel's y̲_l, ȳ_l, y̲_r, ȳ_r (3.5)–(3.8) into out[0:4] (wu_mendel.wu_mendel)."""
    s_lo, s_up = f_lower.sum(), f_upper.sum()
    yl_0, yl_m = _weighted(f_lower, y_left, 0.0, 1.0) / s_lo, _weighted(f_upper, y_left, 0.0, 1.0) / s_up
    yr_0, yr_m = _weighted(f_upper, y_right, 0.0, 1.0) / s_up, _weighted(f_lower, y_right, 0.0, 1.0) / s_lo
    spread = 0.0
    for i in range(f_lower.size):  # Σ(f̄ⁱ − f̲ⁱ), not S̄ − S̲, which cancels where f̲ ≈ f̄
        spread += f_upper[i] - f_lower[i]
    d = spread / s_lo / s_up
    yl_1, yl_max, yr_1, yr_max = y_left.min(), y_left.max(), y_right.min(), y_right.max()
    a, b = _weighted(f_lower, y_left, yl_1, 1.0), _weighted(f_upper, y_left, yl_max, -1.0)
    c, e = _weighted(f_upper, y_right, yr_1, 1.0), _weighted(f_lower, y_right, yr_max, -1.0)
    yl_upper = min(yl_0, yl_m)
    yr_lower = max(yr_0, yr_m)
    out[0] = yl_upper - d * _correction(a, b)
    out[1] = yl_upper
    out[2] = yr_lower
    out[3] = yr_lower + d * _correction(c, e)


@_jit
def reduced(code: int, f_lower, f_upper, y_left, y_right, scratch) -> float:
    """The crisp output of a type-reducing engine: (y_l + y_r)/2 (2.22), or Y_WM (3.9); ``scratch`` (4,)."""
    if code == WU_MENDEL:
        uncertainty_bounds(f_lower, f_upper, y_left, y_right, scratch)
        return 0.25 * (scratch[0] + scratch[1] + scratch[2] + scratch[3])
    interval(code, f_lower, f_upper, y_left, y_right, scratch)
    return 0.5 * (scratch[0] + scratch[1])


@numba.njit(cache=True)
def reduce_rows(code: int, f_lower, f_upper, y_left, y_right, out) -> None:
    """:func:`interval` (out (N, 2)) or :func:`uncertainty_bounds` (out (N, 4)) for N inputs, each (N, M)."""
    for b in range(f_lower.shape[0]):
        if code == WU_MENDEL:
            uncertainty_bounds(f_lower[b], f_upper[b], y_left[b], y_right[b], out[b])
        else:
            interval(code, f_lower[b], f_upper[b], y_left[b], y_right[b], out[b])
