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

import numpy as np

from mrrsim.config.robustness import FunctionExample
from mrrsim.fuzzy import Gaussian, LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.fuzzy.identification import least_squares, regressors
from mrrsim.robustness.allowable import allowable_deviations, epi, robustness_index, rpi
from mrrsim.robustness.design import design_robust, fit_type1

FUNCTIONS = {
    "x + 1/x^2": lambda x: x + 1 / x**2,  # Example 1, Part A
    "x^2 ln(x)": lambda x: x**2 * np.log(x),  # Example 1, Part B
}


def data(example: FunctionExample) -> tuple[np.ndarray, np.ndarray]:
    if example.function not in FUNCTIONS:
        raise ValueError(f"function {example.function!r} is not one of {sorted(FUNCTIONS)}")
    x = np.random.default_rng(example.seed).uniform(*example.domain, example.points)
    return x[:, None], FUNCTIONS[example.function](x)


def _published(
    example: FunctionExample, x: np.ndarray, y: np.ndarray, type1: bool
) -> tuple[RuleBase, float, float, float]:
    """The thesis's sets with consequents by (5.44); returns (base, m, n, e)."""
    p = example.published
    rules = np.arange(len(p.mean))[:, None]
    if type1:
        terms, m, n = [[Gaussian(mu, s) for mu, s in zip(p.mean, p.sigma)]], 1.0, 0.0
    else:
        terms, m, n = (
            [[gaussian_uncertain_std(mu, lo, up) for mu, lo, up in zip(p.mean, p.sigma_lower, p.sigma_upper)]],
            p.m,
            p.n,
        )
    probe = RuleBase(terms, rules, LinearConsequents(np.zeros((len(p.mean), 2))))
    fl, fu = probe.firing_interval(x)
    phi_l, phi_u = regressors(fl, fu, x)
    theta, error = least_squares(phi_l, phi_u, y, m, n)
    base = RuleBase(terms, rules, LinearConsequents(theta.reshape(2, -1).T))
    return base, m, n, float(np.sqrt(error))


def analyse(example: FunctionExample) -> str:
    x, y = data(example)
    t1 = fit_type1(x, y, example.sets)
    design = design_robust(
        x,
        y,
        t1,
        [example.alpha],
        [example.beta],
        dy_des=min(example.dy_des),
        seed=example.seed,
        iterations=example.iterations,
    )
    rows = {
        "ours, T1": (t1.base, 1.0, 0.0, t1.error),
        "ours, IT2": (design.it2.base, design.it2.m, design.it2.n, design.it2.error),
    }
    if example.published is not None:
        rows["thesis's sets, T1"] = _published(example, x, y, True)
        rows["thesis's sets, IT2"] = _published(example, x, y, False)
    lines = [f"## {example.title or example.name}", ""]
    lines += [
        f"f(x) = {example.function}, {example.points} points drawn from {list(example.domain)} (seed {example.seed}); "
        f"{example.sets} Gaussian sets; α = {example.alpha:g}, β = {example.beta:g}.",
        "",
        "| system | m | n | e | R at each ΔY_des (5.27) |",
        "|---|---|---|---|---|",
    ]
    r_values = {}
    for name, (base, m, n, error) in rows.items():
        r = [
            float(robustness_index(allowable_deviations(base, m, n, x, d, example.alpha, example.beta), d)[0])
            for d in example.dy_des
        ]
        r_values[name] = r
        lines.append(f"| {name} | {m:.3f} | {n:.3f} | {error:.4g} | " + ", ".join(f"{v:.4f}" for v in r) + " |")
    lines += ["", f"ΔY_des: {', '.join(f'{d:g}' for d in example.dy_des)}", ""]
    lines.append(
        f"Our design: (5.46) chooses {design.chosen}; RPI (5.48) = {rpi(r_values['ours, T1'][0], r_values['ours, IT2'][0]):.2f} %, "
        f"EPI (5.47) = {epi(t1.error, design.it2.error):.2f} %."
    )
    if example.published is not None:
        r_t1, r_it2 = r_values["thesis's sets, T1"][0], r_values["thesis's sets, IT2"][0]
        e_t1, e_it2 = rows["thesis's sets, T1"][3], rows["thesis's sets, IT2"][3]
        lines.append(f"The thesis's sets: RPI = {rpi(r_t1, r_it2):.2f} %, EPI = {epi(e_t1, e_it2):.2f} %.")
    t = example.thesis
    if t.r_t1 is not None and t.r_it2 is not None:
        lines.append(f"The thesis prints R_T1 = {t.r_t1:g}, R_IT2 = {t.r_it2:g}, RPI = {rpi(t.r_t1, t.r_it2):.2f} %.")
    if t.e_t1 and t.e_it2:
        lines.append(
            "The thesis prints e per ΔY_des: T1 "
            + ", ".join(f"{v:g}" for v in t.e_t1)
            + "; IT2 "
            + ", ".join(f"{v:g}" for v in t.e_it2)
            + "."
        )
    return "\n".join(lines)
