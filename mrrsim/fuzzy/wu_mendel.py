"""Wu–Mendel uncertainty bounds on the type-reduced set, (3.1)–(3.9); (3.10)–(3.16) when crisp.

The four boundary T1 systems are y_l⁽⁰⁾ = Σf̲y_l/S̲, y_l⁽ᴹ⁾ = Σf̄y_l/S̄, y_r⁽⁰⁾ = Σf̄y_r/S̄ and
y_r⁽ᴹ⁾ = Σf̲y_r/S̲ (3.1)–(3.4). The inner bounds are ȳ_l = min(y_l⁽⁰⁾, y_l⁽ᴹ⁾) (3.5) and
y̲_r = **max**(y_r⁽⁰⁾, y_r⁽ᴹ⁾) (3.6); the outer ones subtract or add D·ab/(a + b) and D·cd/(c + d)
(3.7)–(3.8), with D = Σ(f̄ − f̲)/(S̲S̄). Only the smallest and largest end points y¹, yᴹ enter,
so no sorting is needed. A correction is 0 where its a + b (or c + d) is 0: then every rule
output equals y¹ (or the firing weights that multiply the spread vanish), as at e = ė = 0 with
the MRR rule base.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.coverage import require_coverage
from mrrsim.fuzzy.membership import FloatArray


class UncertaintyBounds(NamedTuple):
    """y̲_l ≤ y_l ≤ ȳ_l and y̲_r ≤ y_r ≤ ȳ_r."""

    y_left_lower: FloatArray
    y_left_upper: FloatArray
    y_right_lower: FloatArray
    y_right_upper: FloatArray

    @property
    def y(self) -> FloatArray:
        """Y_WM = ½[(y̲_l + ȳ_l)/2 + (y̲_r + ȳ_r)/2], (3.9)."""
        return 0.25 * (self.y_left_lower + self.y_left_upper + self.y_right_lower + self.y_right_upper)


def _correction(p: FloatArray, q: FloatArray) -> FloatArray:
    """p·q/(p + q), and 0 where p + q = 0 (p, q ≥ 0); as p·(q/(p + q)), so p·q cannot underflow."""
    total = p + q
    return p * np.divide(q, total, out=np.zeros_like(total), where=total > 0)


def wu_mendel(
    f_lower: ArrayLike, f_upper: ArrayLike, y_left: ArrayLike, y_right: ArrayLike | None = None
) -> UncertaintyBounds:
    """Wu–Mendel bounds (3.5)–(3.8); pass only ``y_left`` for crisp (A2-C0) consequents.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y_left
        The rules' outputs, or their left end points for interval consequents, (..., M).
    y_right
        Their right end points; None: crisp consequents (``y_left``).
    """
    fl, fu, yl = (np.asarray(v, dtype=float) for v in (f_lower, f_upper, y_left))
    yr = yl if y_right is None else np.asarray(y_right, dtype=float)
    s_lo = fl.sum(axis=-1)
    require_coverage(s_lo, "lower")
    s_up = fu.sum(axis=-1)
    yl_0, yl_m = (fl * yl).sum(axis=-1) / s_lo, (fu * yl).sum(axis=-1) / s_up
    yr_0, yr_m = (fu * yr).sum(axis=-1) / s_up, (fl * yr).sum(axis=-1) / s_lo
    d = (fu - fl).sum(axis=-1) / s_lo / s_up  # not / (S̲·S̄), which can underflow
    yl_1, yl_max = yl.min(axis=-1, keepdims=True), yl.max(axis=-1, keepdims=True)
    yr_1, yr_max = yr.min(axis=-1, keepdims=True), yr.max(axis=-1, keepdims=True)
    a, b = (fl * (yl - yl_1)).sum(axis=-1), (fu * (yl_max - yl)).sum(axis=-1)
    c, e = (fu * (yr - yr_1)).sum(axis=-1), (fl * (yr_max - yr)).sum(axis=-1)
    yl_upper = np.minimum(yl_0, yl_m)
    yr_lower = np.maximum(yr_0, yr_m)
    return UncertaintyBounds(yl_upper - d * _correction(a, b), yl_upper, yr_lower, yr_lower + d * _correction(c, e))


def wu_mendel_weights(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The m(x) and n(x) of Proposition 1, (3.30)–(3.37), for crisp consequents y.

    With Y̲ = Σf̲y/Σf̲ and Ȳ = Σf̄y/Σf̄, Y_WM = (½ + g₁)Y̲ + (½ + g₂)Ȳ (3.35), where
    g₁Y̲ = −¼·D·ab/(a + b) and g₂Ȳ = ¼·D·cd/(c + d) are the corrections of (3.7)–(3.8). Returns
    m = ½ + g₁ and n = ½ + g₂ (NaN where Y̲ or Ȳ is 0, where they are undefined).

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    """
    fl, fu, yv = (np.asarray(v, dtype=float) for v in (f_lower, f_upper, y))
    s_lo, s_up = fl.sum(axis=-1), fu.sum(axis=-1)
    require_coverage(s_lo, "lower")
    low, up = (fl * yv).sum(axis=-1) / s_lo, (fu * yv).sum(axis=-1) / s_up
    d = (fu - fl).sum(axis=-1) / s_lo / s_up
    y1, ym = yv.min(axis=-1, keepdims=True), yv.max(axis=-1, keepdims=True)
    ab = _correction((fl * (yv - y1)).sum(axis=-1), (fu * (ym - yv)).sum(axis=-1))
    cd = _correction((fu * (yv - y1)).sum(axis=-1), (fl * (ym - yv)).sum(axis=-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        m = 0.5 - 0.25 * d * ab / np.where(low == 0, np.nan, low)
        n = 0.5 + 0.25 * d * cd / np.where(up == 0, np.nan, up)
    return m, n
