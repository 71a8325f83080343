"""Maximum allowable input deviations, (5.24)–(5.27), and the indices of Sec. 5.4 (5.39)–(5.48).

At each sampling point the deviation of the output is ΔY ≈ gᵀΔx with g = Xˡ + Xᵘ (5.21). The
thesis asks to "maximise |Δx₁| … |Δx_p|" subject to |ΔY| ≤ ΔY_des (5.24) and −βⱼ ≤ Δxⱼ ≤ αⱼ
(5.25). **Scalarisation** (ours; the thesis does not state one): find per-input allowances
dⱼ ≥ 0 such that *every* deviation with |Δxⱼ| ≤ dⱼ keeps |ΔY| ≤ ΔY_des, i.e. Σⱼ|gⱼ|dⱼ ≤ ΔY_des,
with dⱼ ≤ min(αⱼ, βⱼ); first maximise the smallest dⱼ (max–min, every input gets the same
allowance until a bound stops it), then, with that floor kept, the sum of the dⱼ (the slack
goes to the inputs that can take it). Both stages are linear programs (``linprog``, HiGHS).
Their solution also has a closed form, used where many points are solved repeatedly (the
design search): stage 1 gives every input s = min(min capⱼ, ΔY_des/Σ|gⱼ|); stage 2 is a
fractional knapsack, the budget left over going to the least sensitive inputs first, each up to
its cap. Tests hold the two to each other. Over the sampling points the allowance is the
smallest, (5.26).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linprog

from mrrsim.fuzzy import RuleBase
from mrrsim.fuzzy.membership import FloatArray
from mrrsim.robustness.sensitivity import sensitivities


def _positive(value: float, name: str) -> float:
    value = float(value)
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value}")
    return value


def _caps(g: np.ndarray, alpha: ArrayLike, beta: ArrayLike) -> np.ndarray:
    n = g.shape[-1]
    bounds = {"alpha": np.asarray(alpha, dtype=float), "beta": np.asarray(beta, dtype=float)}
    for name, value in bounds.items():
        if value.ndim > 1 or value.size not in (1, n):
            raise ValueError(f"{name} must be one number or one per input ({n}), got shape {value.shape}")
    cap = np.broadcast_to(np.minimum(bounds["alpha"], bounds["beta"]), (n,))
    if (cap < 0).any() or not np.isfinite(cap).all():
        raise ValueError("alpha and beta must be finite and >= 0")
    if not np.isfinite(g).all():
        raise ValueError("the sensitivities must be finite")
    return cap


def point_allowance(g: ArrayLike, dy_des: float, alpha: ArrayLike, beta: ArrayLike) -> FloatArray:
    """The allowances dⱼ at one point by the two linear programs (the module's scalarisation), (n,).

    Parameters
    ----------
    g
        The output's gradient ∂Y/∂x at the point, (n,).
    dy_des
        ΔY_des.
    alpha, beta
        The bounds α, β per input.
    """
    g = np.abs(np.asarray(g, dtype=float))
    dy_des = _positive(dy_des, "dy_des")
    cap = _caps(g, alpha, beta)
    n = len(g)
    # Stage 1: maximise s with dⱼ ≥ s, Σ|gⱼ|dⱼ ≤ ΔY_des, 0 ≤ dⱼ ≤ capⱼ. Variables [d₁ … dₙ, s].
    c = np.zeros(n + 1)
    c[-1] = -1.0
    A = np.vstack([np.append(g, 0.0), np.hstack([-np.eye(n), np.ones((n, 1))])])
    b = np.concatenate([[dy_des], np.zeros(n)])
    bounds = [(0.0, float(cap[j])) for j in range(n)] + [(0.0, None)]
    first = linprog(c, A_ub=A, b_ub=b, bounds=bounds, method="highs")
    if first.status != 0:
        raise ValueError(f"the allowance LP failed: {first.message}")
    floor = first.x[-1]
    # Stage 2: keep dⱼ ≥ floor and maximise Σdⱼ.
    second = linprog(
        -np.ones(n), A_ub=g[None, :], b_ub=[dy_des], bounds=[(floor, float(cap[j])) for j in range(n)], method="highs"
    )
    if second.status != 0:
        raise ValueError(f"the allowance LP failed: {second.message}")
    return second.x


def greedy_allowances(g: ArrayLike, dy_des: float, alpha: ArrayLike, beta: ArrayLike) -> FloatArray:
    """The same allowances as :func:`point_allowance`, in closed form, for many points at once:
    g (P, n) -> (P, n)."""
    g = np.abs(np.atleast_2d(np.asarray(g, dtype=float)))
    dy_des = _positive(dy_des, "dy_des")
    cap = _caps(g, alpha, beta)
    total = g.sum(axis=1)
    with np.errstate(divide="ignore"):
        s = np.minimum(cap.min(), np.where(total > 0, dy_des / total, np.inf))
    d = np.broadcast_to(s[:, None], g.shape).copy()
    budget = dy_des - s * total
    for j in np.argsort(g, axis=1, kind="stable").T:  # least sensitive input first, per point
        rows = np.arange(len(g))
        gj, room = g[rows, j], cap[j] - d[rows, j]
        with np.errstate(divide="ignore", invalid="ignore"):
            extra = np.where(gj > 0, np.minimum(room, budget / np.where(gj > 0, gj, 1.0)), room)
        extra = np.maximum(extra, 0.0)
        d[rows, j] += extra
        budget = np.maximum(budget - gj * extra, 0.0)
    return d


@dataclasses.dataclass(frozen=True)
class Allowances:
    """The allowable input deviations of a system at its sampling points, (5.24)–(5.26)."""

    per_point: FloatArray
    """(P, n): the allowance of each input at each point."""

    @property
    def overall(self) -> FloatArray:
        """(5.26): the smallest allowance of each input over the points, (n,)."""
        return self.per_point.min(axis=0)


def allowable_deviations(
    base: RuleBase,
    m: float,
    n: float,
    x: ArrayLike,
    dy_des: float,
    alpha: ArrayLike,
    beta: ArrayLike,
    method: str = "lp",
) -> Allowances:
    """The allowances at every sampling point ``x`` (P, n) for |ΔY| ≤ ``dy_des``, (5.24)–(5.26);
    ``method`` "lp" (HiGHS, per point) or "closed" (:func:`greedy_allowances`, all at once).

    Parameters
    ----------
    base
        The rule base.
    m, n
        The m/n engine's weights (3.29); a T1 base: m + n = 1.
    x
        The sampling points (P, n).
    dy_des
        ΔY_des, the output deviation allowed.
    alpha, beta
        The bounds α, β of (5.24)–(5.25) per input.
    method
        ``"lp"`` (HiGHS, per point) or ``"closed"`` (the closed form, all points at once).
    """
    dy_des = _positive(dy_des, "dy_des")
    if method not in ("lp", "closed"):
        raise ValueError(f"method must be 'lp' or 'closed', got {method!r}")
    X_l, X_u = sensitivities(base, m, n, x)
    g = X_l + X_u
    if method == "closed":
        return Allowances(greedy_allowances(g, dy_des, alpha, beta))
    return Allowances(np.array([point_allowance(row, dy_des, alpha, beta) for row in g]))


def robustness_index(allowances: Allowances, dy_des: float) -> FloatArray:
    """R_i = max|Δxᵢ| / ΔY_des (5.27), per input, from the aggregated allowances (5.26).

    Parameters
    ----------
    allowances
        The allowances at the sampling points.
    dy_des
        ΔY_des they were computed for.
    """
    return allowances.overall / _positive(dy_des, "dy_des")


def deviation_bound(m: float, n: float, y_now: ArrayLike, y_deviated: ArrayLike, type1: bool = False) -> FloatArray:
    """The bound on |ΔY| of (5.39)–(5.42): (|m| + |n|)(y¹_max + y²_max) for IT2, y¹_max + y²_max
    for T1, with y¹_max = maxᵢ|yᵢ(x*)| and y²_max = maxᵢ|yᵢ(x* + Δx*)| (rule outputs (…, M)).

    Parameters
    ----------
    m, n
        The m/n engine's weights.
    y_now
        The rule outputs at x*, (…, M).
    y_deviated
        The rule outputs at x* + Δx*, (…, M).
    type1
        The T1 bound (no |m| + |n| factor).
    """
    total = np.abs(np.asarray(y_now, dtype=float)).max(axis=-1) + np.abs(np.asarray(y_deviated, dtype=float)).max(
        axis=-1
    )
    return total if type1 else (abs(m) + abs(n)) * total


def epi(error_t1: float, error_it2: float) -> float:
    """Error performance index (5.47): (|e_T1| − |e_IT2|)/|e_T1| × 100, %.

    Parameters
    ----------
    error_t1
        e_T1, the T1 system's error.
    error_it2
        e_IT2, the IT2 system's error.
    """
    if error_t1 == 0:
        raise ValueError("error_t1 is 0: EPI (5.47) is undefined")
    return (abs(error_t1) - abs(error_it2)) / abs(error_t1) * 100.0


def rpi(allowance_t1: float, allowance_it2: float) -> float:
    """Robustness performance index (5.48): (max|Δx|_IT2 − max|Δx|_T1)/max|Δx|_T1 × 100, %.

    Parameters
    ----------
    allowance_t1
        max|Δx| of the T1 system.
    allowance_it2
        max|Δx| of the IT2 system.
    """
    if allowance_t1 == 0:
        raise ValueError("allowance_t1 is 0: RPI (5.48) is undefined")
    return (allowance_it2 - allowance_t1) / allowance_t1 * 100.0
