"""The design procedure of Sec. 5.4: a T1 TSK fit, then an IT2 TSK chosen for robustness.

1. T1 (in the ANFIS manner): Gaussian sets on each input, one rule per combination of sets,
   first-order consequents by least squares (3.52) for the current sets, and the sets' means
   and widths by Levenberg–Marquardt steps on the training residual (``scipy.optimize.
   least_squares``, the consequents re-solved inside every residual evaluation). e_T1 (5.43).
2. IT2: the T1 means are kept; each set gets σ_l = s_l·σ and σ_u = s_u·σ (0.5 ≤ s_l ≤ 1 ≤ s_u ≤ 2), and
   s_l, s_u, m, n are searched by differential evolution (seeded), the consequents by the
   pseudo-inverse (5.44) at every candidate. The objective is the robustness index R (5.27) of
   the least robust input at ``dy_des`` (at first order R does not depend on ΔY_des until the
   bounds α, β bind), maximised subject to e_T2 ≤ e_T1 (5.46), handled as a penalty.
   ``widths="shared"`` (the default) searches one s_l and one s_u for all sets: the IT2 tables
   the thesis prints have σ_l/σ and σ_u/σ the same for all sets of a system (e.g. 0.9 and 1.3 in
   Tables 5.8 and 5.17; the one exception is Table 5.3's σ_u, 0.93–1.01), so that is evidently
   what its GA searched; ``"per_set"`` gives every set its own pair (2K + 2 parameters, not 4).
3. (5.46): IT2 is chosen if the constraint holds at the optimum, else T1.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import differential_evolution, least_squares

from mrrsim.fuzzy import Gaussian, LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.fuzzy.identification import least_squares as consequents_by_least_squares
from mrrsim.fuzzy.identification import regressors
from mrrsim.robustness.allowable import allowable_deviations, robustness_index


def _grid_rules(n_inputs: int, sets_per_input: int) -> np.ndarray:
    return np.array(list(itertools.product(range(sets_per_input), repeat=n_inputs)), dtype=np.intp)


def _validate(x: ArrayLike, y: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    if x.ndim != 2 or y.ndim != 1 or len(x) != len(y):
        raise ValueError(f"x must be (points, inputs) and y (points,), got {x.shape} and {y.shape}")
    if not len(y):
        raise ValueError("x and y are empty")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise ValueError("x and y must be finite")
    return x, y


@dataclasses.dataclass(frozen=True)
class TskDesign:
    """A designed TSK system: its rule base, m and n (T1: m + n = 1 on f̲ = f̄), and its error."""

    base: RuleBase
    m: float
    n: float
    error: float
    """Root of the sum of squared training errors, √e (5.43)/(5.45)."""
    means: np.ndarray
    sigma_lower: np.ndarray
    sigma_upper: np.ndarray


def _base(means, sig_l, sig_u, rules, theta, type1: bool) -> RuleBase:
    terms = [
        [
            Gaussian(mu, sl) if type1 else gaussian_uncertain_std(mu, sl, su)
            for mu, sl, su in zip(means[j], sig_l[j], sig_u[j])
        ]
        for j in range(means.shape[0])
    ]
    M = len(rules)
    coefficients = theta.reshape(-1, M).T  # θ = [a¹₀ … aᴹ₀, a¹₁ … aᴹ₁, …] (3.51)
    return RuleBase(terms, rules, LinearConsequents(coefficients))


def _firing(means, sig_l, sig_u, rules, x) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper product firing (P, M) straight from banks of the fuzzy core's Gaussian,
    without building a RuleBase (and its FOU check) for every candidate of the searches."""

    def mu(sig):
        per_input = Gaussian(means, sig)(x[:, :, None])  # (P, n, K)
        return np.prod([per_input[:, j, rules[:, j]] for j in range(x.shape[1])], axis=0)

    return mu(sig_l), mu(sig_u)


def _consequents(means, sig_l, sig_u, rules, x, y, m, n) -> tuple[np.ndarray, float, np.ndarray]:
    """θ by least squares (3.52)/(5.44) for the given sets, its e_t (3.53), and the design
    matrix mφ̲ + nφ̄ whose product with θ is the system's output at ``x``."""
    phi_l, phi_u = regressors(*_firing(means, sig_l, sig_u, rules, x), x)
    theta, error = consequents_by_least_squares(phi_l, phi_u, y, m, n)
    return theta, error, m * phi_l + n * phi_u


def fit_type1(x: ArrayLike, y: ArrayLike, sets_per_input: int, iterations: int = 200) -> TskDesign:
    """Step 1: the T1 TSK fit, sets evenly spread over each input's range to start;
    ``iterations`` caps the residual evaluations (about one per LM step; those of the
    finite-difference Jacobian, one per MF parameter per step, are not counted)."""
    x, y = _validate(x, y)
    n_inputs = x.shape[1]
    rules = _grid_rules(n_inputs, sets_per_input)
    lo, hi = x.min(axis=0), x.max(axis=0)
    means0 = np.linspace(lo, hi, sets_per_input).T  # (n, K)
    sigma0 = np.repeat(((hi - lo) / (sets_per_input - 1) / 2.0)[:, None], sets_per_input, axis=1)

    def unpack(p):
        k = n_inputs * sets_per_input
        return p[:k].reshape(n_inputs, sets_per_input), np.exp(p[k:]).reshape(n_inputs, sets_per_input)

    def residual(p):
        means, sig = unpack(p)
        theta, _, design = _consequents(means, sig, sig, rules, x, y, 1.0, 0.0)
        return design @ theta - y

    p0 = np.concatenate([means0.ravel(), np.log(sigma0).ravel()])
    fit = least_squares(residual, p0, method="lm", max_nfev=iterations)
    means, sig = unpack(fit.x)
    theta, error, _ = _consequents(means, sig, sig, rules, x, y, 1.0, 0.0)
    return TskDesign(_base(means, sig, sig, rules, theta, True), 1.0, 0.0, float(np.sqrt(error)), means, sig, sig)


@dataclasses.dataclass(frozen=True)
class RobustDesign:
    t1: TskDesign
    it2: TskDesign
    r_t1: np.ndarray
    """R per input of the T1 system (5.27)."""
    r_it2: np.ndarray
    chosen: str
    """"IT2" if (5.46) is feasible, else "T1"."""


def design_robust(
    x: ArrayLike,
    y: ArrayLike,
    t1: TskDesign,
    alpha: ArrayLike,
    beta: ArrayLike,
    dy_des: float = 0.01,
    seed: int = 0,
    m_range: tuple[float, float] = (0.001, 1.5),
    iterations: int = 60,
    population: int = 15,
    widths: str = "shared",
) -> RobustDesign:
    """Steps 2–3 of Sec. 5.4 from a T1 design ``t1`` on the same data."""
    x, y = _validate(x, y)
    if widths not in ("shared", "per_set"):
        raise ValueError(f"widths must be 'shared' or 'per_set', got {widths!r}")
    means, sigma = t1.means, t1.sigma_lower
    rules = t1.base.antecedents
    K = means.size if widths == "per_set" else 1

    def build(p):
        s_l, s_u, m, n = p[:K], p[K : 2 * K], p[-2], p[-1]
        shape = means.shape if widths == "per_set" else (1,)
        sig_l, sig_u = sigma * s_l.reshape(shape), sigma * s_u.reshape(shape)
        theta, error, _ = _consequents(means, sig_l, sig_u, rules, x, y, m, n)  # (5.44)
        return sig_l, sig_u, m, n, theta, float(np.sqrt(error))

    def index(base, m, n):
        return robustness_index(allowable_deviations(base, m, n, x, dy_des, alpha, beta, method="closed"), dy_des)

    def objective(p):
        sig_l, sig_u, m, n, theta, error = build(p)
        r = index(_base(means, sig_l, sig_u, rules, theta, False), m, n)
        return -float(r.min()) + 1e3 * max(0.0, error - t1.error) / max(t1.error, 1e-12)

    bounds = [(0.5, 1.0)] * K + [(1.0, 2.0)] * K + [m_range, m_range]
    found = differential_evolution(
        objective, bounds, seed=seed, maxiter=iterations, popsize=population, tol=1e-8, polish=False
    )
    sig_l, sig_u, m, n, theta, error = build(found.x)
    it2 = TskDesign(_base(means, sig_l, sig_u, rules, theta, False), float(m), float(n), error, means, sig_l, sig_u)
    r_t1 = index(t1.base, 1.0, 0.0)
    r_it2 = index(it2.base, it2.m, it2.n)
    return RobustDesign(t1, it2, r_t1, r_it2, "IT2" if error <= t1.error else "T1")
