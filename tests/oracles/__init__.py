"""Independent reference implementations that the tests compare mrrsim against.

They share no code with mrrsim: brute force over every corner of the firing box, and exact
rational arithmetic for switch points and ties.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np


def corner_centroids(f_lower, f_upper, y):
    """Σfⁱyⁱ/Σfⁱ at every one of the 2^M corners fⁱ ∈ {f̲ⁱ, f̄ⁱ}; corners with Σf = 0 dropped."""
    f_lower, f_upper, y = (np.asarray(v, dtype=float) for v in (f_lower, f_upper, y))
    m = f_lower.shape[-1]
    corners = np.array(list(itertools.product((False, True), repeat=m)))
    f = np.where(corners, f_upper, f_lower)
    den = f.sum(axis=1)
    keep = den > 0
    return (f[keep] @ y) / den[keep]


def brute_force_interval(f_lower, f_upper, y_left, y_right=None):
    """(y_l, y_r) of (2.15) by enumerating all 2^M corners."""
    y_right = y_left if y_right is None else y_right
    return corner_centroids(f_lower, f_upper, y_left).min(), corner_centroids(f_lower, f_upper, y_right).max()


def exact_switch_points(f_lower, f_upper, y):
    """(y_l, y_r, L, R) in exact rationals: switch points 1..max(M-1, 1), smallest among ties."""
    fl = [Fraction(v) for v in f_lower]
    fu = [Fraction(v) for v in f_upper]
    yy = [Fraction(v) for v in y]
    order = sorted(range(len(yy)), key=lambda i: yy[i])
    fl, fu, yy = [fl[i] for i in order], [fu[i] for i in order], [yy[i] for i in order]
    m = len(yy)
    ks = range(1, max(m - 1, 1) + 1)

    def centroid(k, first, second):
        w = first[:k] + second[k:]
        return sum(wi * yi for wi, yi in zip(w, yy)) / sum(w)

    left = [centroid(k, fu, fl) for k in ks]
    right = [centroid(k, fl, fu) for k in ks]
    y_l, y_r = min(left), max(right)
    return y_l, y_r, 1 + left.index(y_l), 1 + right.index(y_r), left, right
