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
from typing import Callable

import numpy as np

from mrrsim.fuzzy import weighted_average, wu_mendel_weights


@dataclasses.dataclass(frozen=True)
class TuningBounds:
    m: tuple[float, float]
    n: tuple[float, float]
    points: int
    excluded: int
    """Grid points left out because Y̲ or Ȳ was within ``tol`` of 0 there."""


def tuning_bounds(
    coefficients: np.ndarray,
    firing: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    box: np.ndarray,
    points: int = 41,
    tol: float = 1e-3,
) -> TuningBounds:
    """m and n bounds of a system with rule outputs yⁱ = coefficientsⁱ·x and lower and upper
    firing strengths ``firing(x)``, over the box ((order, 2) bounds, one row per state).

    ``tol`` is relative to the largest |rule output| on the grid."""
    box = np.atleast_2d(np.asarray(box, dtype=float))
    if box.shape != (coefficients.shape[1], 2) or not (box[:, 0] < box[:, 1]).all():
        raise ValueError(f"box must hold [low, high] with low < high for each of {coefficients.shape[1]} states")
    axes = [np.linspace(low, high, points) for low, high in box]
    states = [np.array(s) for s in itertools.product(*axes)]
    scale = max(float(np.abs(coefficients @ s).max()) for s in states) or 1.0
    ms, ns, excluded = [], [], 0
    for state in states:
        lower, upper = firing(state)
        y = coefficients @ state
        low, up = weighted_average(lower, y), weighted_average(upper, y)
        if abs(low) < tol * scale or abs(up) < tol * scale:
            excluded += 1
            continue
        m, n = wu_mendel_weights(lower, upper, y)
        ms.append(float(m))
        ns.append(float(n))
    if not ms:
        raise ValueError("every grid point was left out: the outputs vanish on the whole box")
    return TuningBounds((min(ms), max(ms)), (min(ns), max(ns)), len(states), excluded)


def inside(bounds: TuningBounds, m: float, n: float) -> bool:
    """Whether (m, n) lies within the bounds."""
    return bounds.m[0] <= m <= bounds.m[1] and bounds.n[0] <= n <= bounds.n[1]


def bounds_table(
    bounds: dict[str, TuningBounds], thesis: tuple[tuple[float, float], tuple[float, float]] | None
) -> list[str]:
    """Markdown rows: each estimate (with the points left out) and the thesis's bounds, if given."""
    lines = ["| system, tol | m (or m′) | n (or n′) | points left out |", "|---|---|---|---|"]
    for name, b in bounds.items():
        lines.append(
            f"| {name} | [{b.m[0]:.3f}, {b.m[1]:.3f}] | [{b.n[0]:.3f}, {b.n[1]:.3f}] | {b.excluded}/{b.points} |"
        )
    if thesis is not None:
        (lo_m, hi_m), (lo_n, hi_n) = thesis
        lines.append(f"| controller, thesis | [{lo_m:g}, {hi_m:g}] | [{lo_n:g}, {hi_n:g}] | – |")
    return lines
