"""Bounds on an IT2 TSK system's m and n over a box of states, (3.38)–(3.41) and (3.94)–(3.97).

By Proposition 1 (3.30)–(3.37) the Wu–Mendel output is Y_WM(x) = m(x)Y̲(x) + n(x)Ȳ(x), with
m(x) = ½ + g₁(x) and n(x) = ½ + g₂(x) (:func:`mrrsim.fuzzy.wu_mendel_weights`). The thesis bounds
g₁ and g₂ from the ranges of the physical quantities in them; here they are estimated by
evaluating m(x) and n(x) on a uniform grid over the state box. Where Y̲ or Ȳ is near 0 (a rule
output crossing zero) g₁ or g₂ is unbounded; those points are left out and counted.
"""

from __future__ import annotations

import dataclasses
import itertools
from typing import Sequence

import numpy as np

from mrrsim.fuzzy import IntervalSet, wu_mendel_weights
from mrrsim.stability.siso_sim import firing_interval


@dataclasses.dataclass(frozen=True)
class TuningBounds:
    m: tuple[float, float]
    n: tuple[float, float]
    points: int
    excluded: int
    """Grid points left out because Y̲ or Ȳ was within ``tol`` of 0 there."""


def tuning_bounds(
    coefficients: np.ndarray,
    sets: Sequence[Sequence[IntervalSet]],
    box: tuple[float, float],
    points: int = 41,
    tol: float = 1e-3,
) -> TuningBounds:
    """m and n bounds of a system with rules yⁱ = coefficientsⁱ·x over x ∈ box^order.

    ``tol`` is relative to the largest |rule output| on the grid."""
    order = coefficients.shape[1]
    axis = np.linspace(*box, points)
    ms, ns, excluded = [], [], 0
    states = [np.array(s) for s in itertools.product(axis, repeat=order)]
    scale = max(float(np.abs(coefficients @ s).max()) for s in states) or 1.0
    for state in states:
        lower, upper = firing_interval(sets, state)
        y = coefficients @ state
        low, up = lower @ y / lower.sum(), upper @ y / upper.sum()
        if abs(low) < tol * scale or abs(up) < tol * scale:
            excluded += 1
            continue
        m, n = wu_mendel_weights(lower, upper, y)
        ms.append(float(m))
        ns.append(float(n))
    if not ms:
        raise ValueError("every grid point was left out: the outputs vanish on the whole box")
    return TuningBounds((min(ms), max(ms)), (min(ns), max(ns)), len(states), excluded)
