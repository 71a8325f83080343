"""Run a function-approximation example of Sec. 5.5 (Example 1): data as the thesis describes
it (seeded), our T1 fit and robust IT2 design (Sec. 5.4), the thesis's own published sets run
through the same analysis (consequents by (5.44), which it does not print), and R, RPI, e and
EPI beside the thesis's numbers.

e is the root of the sum of squared training errors. The thesis's e changes with ΔY_des in
its tables, which no definition it gives explains (its designs are not said to depend on
ΔY_des); ours is one number per design, and R (5.27) is independent of ΔY_des at first order
until the bounds α, β bind, as the thesis itself notes after (5.52).
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from mrrsim.config.robustness import FunctionExample
from mrrsim.fuzzy import Gaussian, LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.fuzzy.identification import least_squares, regressors
from mrrsim.robustness.allowable import allowable_deviations, epi, robustness_index, rpi
from mrrsim.robustness.design import RobustDesign, design_robust, fit_type1

FUNCTIONS = {  # name -> (inputs, f of the columns)
    "x + 1/x^2": (1, lambda x: x + 1 / x**2),  # Example 1, Part A
    "x^2 ln(x)": (1, lambda x: x**2 * np.log(x)),  # Example 1, Part B
    "sin(x1)/x1 * sin(x2)/x2": (2, lambda a, b: np.sinc(a / np.pi) * np.sinc(b / np.pi)),  # Example 2
    "(1 + x^-0.5 + y^-1 + z^-1.5)^2": (3, lambda x, y, z: (1 + x**-0.5 + y**-1 + z**-1.5) ** 2),  # Example 3
}


def data(example: FunctionExample) -> tuple[np.ndarray, np.ndarray]:
    if example.function not in FUNCTIONS:
        raise ValueError(f"function {example.function!r} is not one of {sorted(FUNCTIONS)}")
    inputs, f = FUNCTIONS[example.function]
    if inputs != len(example.domain):
        raise ValueError(f"function {example.function!r} takes {inputs} inputs, but domain gives {len(example.domain)}")
    low, high = np.array(example.domain).T
    x = np.random.default_rng(example.seed).uniform(low, high, (example.points, inputs))
    return x, f(*x.T)


def _published(
    example: FunctionExample, x: np.ndarray, y: np.ndarray, type1: bool
) -> tuple[RuleBase, float, float, float]:
    """The thesis's sets with consequents by (5.44); returns (base, m, n, e)."""
    p = example.published
    if type1:
        terms, m, n = [[Gaussian(mu, s) for mu, s in zip(i.mean, i.sigma)] for i in p.inputs], 1.0, 0.0
    else:
        terms = [[gaussian_uncertain_std(*g) for g in zip(i.mean, i.sigma_lower, i.sigma_upper)] for i in p.inputs]
        m, n = p.m, p.n
    rules = np.array(list(itertools.product(*(range(len(i.mean)) for i in p.inputs))), dtype=np.intp)
    order = x.shape[1] + 1
    probe = RuleBase(terms, rules, LinearConsequents(np.zeros((len(rules), order))))
    fl, fu = probe.firing_interval(x)
    phi_l, phi_u = regressors(fl, fu, x)
    theta, error = least_squares(phi_l, phi_u, y, m, n)
    base = RuleBase(terms, rules, LinearConsequents(theta.reshape(order, -1).T))
    return base, m, n, float(np.sqrt(error))


@dataclasses.dataclass(frozen=True)
class Study:
    """One function's designs and indices: ``systems`` maps a row name ("ours, T1", "thesis's
    sets, IT2", …) to (rule base, m, n, e), ``r`` the same names to R per ΔY_des per input."""

    design: RobustDesign
    systems: dict[str, tuple[RuleBase, float, float, float]]
    r: dict[str, list[np.ndarray]]


def study(example: FunctionExample) -> Study:
    """Data, our T1 fit and robust IT2 design (Sec. 5.4), the thesis's sets, and R (5.27) of each
    at every ΔY_des by the allowance LPs (5.24)–(5.26)."""
    x, y = data(example)
    k = x.shape[1]
    caps = ([example.alpha] * k, [example.beta] * k)
    t1 = fit_type1(x, y, example.sets, iterations=example.fit_iterations)
    design = design_robust(
        x,
        y,
        t1,
        *caps,
        dy_des=min(example.dy_des),
        seed=example.seed,
        iterations=example.iterations,
        population=example.population,
        widths=example.widths,
    )
    systems = {
        "ours, T1": (t1.base, 1.0, 0.0, t1.error),
        "ours, IT2": (design.it2.base, design.it2.m, design.it2.n, design.it2.error),
    }
    if example.published is not None:
        systems["thesis's sets, T1"] = _published(example, x, y, True)
        systems["thesis's sets, IT2"] = _published(example, x, y, False)
    r = {
        name: [robustness_index(allowable_deviations(base, m, n, x, d, *caps), d) for d in example.dy_des]
        for name, (base, m, n, _) in systems.items()
    }
    return Study(design, systems, r)


def _width_ratios(example: FunctionExample, design: RobustDesign) -> dict[str, str]:
    """σ_l/σ and σ_u/σ of the IT2 rows against their T1 widths, as 'low–high' ranges."""

    def span(ratio) -> str:
        low, high = float(np.min(ratio)), float(np.max(ratio))
        return f"{low:.3f}" if np.isclose(low, high, rtol=1e-3) else f"{low:.3f}–{high:.3f}"

    t1 = design.t1.sigma_lower
    shown = {"ours, IT2": (span(design.it2.sigma_lower / t1), span(design.it2.sigma_upper / t1))}
    if example.published is not None:
        inputs = example.published.inputs
        sigma = np.concatenate([i.sigma for i in inputs])
        shown["thesis's sets, IT2"] = tuple(
            span(np.concatenate([getattr(i, side) for i in inputs]) / sigma) for side in ("sigma_lower", "sigma_upper")
        )
    return {name: f"{low} | {high}" for name, (low, high) in shown.items()}


def report(example: FunctionExample, result: Study) -> str:
    """The analogue of the example's tables (Tables 5.2–5.20): our systems and the thesis's sets
    side by side with the printed numbers."""
    lines = [f"## {example.title or example.name}", ""]
    lines += [
        f"f = {example.function}, {example.points} points drawn from {[list(d) for d in example.domain]} "
        f"(seed {example.seed}); {example.sets} Gaussian sets per input; α = {example.alpha:g}, β = {example.beta:g}.",
        "",
        "| system | m | n | σ_l/σ | σ_u/σ | e | R per input at each ΔY_des (5.27) |",
        "|---|---|---|---|---|---|---|",
    ]
    ratios = _width_ratios(example, result.design)
    for name, (_, m, n, error) in result.systems.items():
        shown = "; ".join("(" + ", ".join(f"{v:.4f}" for v in row) + ")" for row in result.r[name])
        widths = ratios.get(name, "1 | 1")
        lines.append(f"| {name} | {m:.3f} | {n:.3f} | {widths} | {error:.4g} | {shown} |")
    lines += ["", f"ΔY_des: {', '.join(f'{d:g}' for d in example.dy_des)}", ""]

    def rpis(a, b) -> str:
        return ", ".join(f"{rpi(u, v) + 0.0:.2f} %" for u, v in zip(a, b))

    r, e = result.r, {name: row[3] for name, row in result.systems.items()}
    lines.append(
        f"Our design: (5.46) chooses {result.design.chosen}; RPI (5.48) at the first ΔY_des = "
        f"{rpis(r['ours, T1'][0], r['ours, IT2'][0])}, EPI (5.47) = {epi(e['ours, T1'], e['ours, IT2']):.2f} %."
    )
    if example.published is not None:
        t1, it2 = "thesis's sets, T1", "thesis's sets, IT2"
        lines.append(f"The thesis's sets: RPI = {rpis(r[t1][0], r[it2][0])}, EPI = {epi(e[t1], e[it2]):.2f} %.")
    t = example.thesis
    if t.r_t1 and t.r_it2:
        shown = lambda rows: "; ".join("(" + ", ".join(f"{v:g}" for v in row) + ")" for row in rows)  # noqa: E731
        lines.append(
            f"The thesis prints R_T1 = {shown(t.r_t1)}, R_IT2 = {shown(t.r_it2)}; RPI at the first: {rpis(t.r_t1[0], t.r_it2[0])}."
        )
    if t.e_t1 and t.e_it2:
        lines.append(
            "The thesis prints e per ΔY_des: T1 "
            + ", ".join(f"{v:g}" for v in t.e_t1)
            + "; IT2 "
            + ", ".join(f"{v:g}" for v in t.e_it2)
            + "."
        )
    return "\n".join(lines)


def analyse(example: FunctionExample) -> str:
    """Run a function-approximation example and return its report."""
    return report(example, study(example))
