"""Run the examples of Sec. 5.5: data as the thesis describes it (seeded), our T1 fit and robust
IT2 design (Sec. 5.4), the thesis's own published sets run through the same analysis
(consequents by (5.44), which it does not print), and R, RPI, e and EPI beside the thesis's
numbers. Examples 1–3 approximate a function (:func:`analyse`); Examples 4–5 identify a
plant's static parts and then simulate the plant with deviated inputs (:func:`analyse_plant`).

e is the root of the sum of squared training errors. The thesis's e changes with ΔY_des in
its tables, which no definition it gives explains (its designs are not said to depend on
ΔY_des); ours is one number per design, and R (5.27) is independent of ΔY_des at first order
until the bounds α, β bind, as the thesis itself notes after (5.52).
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrrsim.config.kinds import load_config
from mrrsim.config.robustness import FunctionExample, PlantExample
from mrrsim.fuzzy import FuzzySystem, Gaussian, LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.fuzzy.identification import least_squares, regressors
from mrrsim.robustness.allowable import allowable_deviations, epi, robustness_index, rpi
from mrrsim.robustness.design import RobustDesign, design_robust, fit_type1
from mrrsim.robustness.figures import function_figure, plant_figure
from mrrsim.robustness.plants import PLANTS, respond, sinusoid
from mrrsim.robustness.printed import indices, table

FUNCTIONS = {  # name -> (inputs, f of the columns)
    "x + 1/x^2": (1, lambda x: x + 1 / x**2),  # Example 1, Part A
    "x^2 ln(x)": (1, lambda x: x**2 * np.log(x)),  # Example 1, Part B
    "sin(x1)/x1 * sin(x2)/x2": (2, lambda a, b: np.sinc(a / np.pi) * np.sinc(b / np.pi)),  # Example 2
    "(1 + x^-0.5 + y^-1 + z^-1.5)^2": (3, lambda x, y, z: (1 + x**-0.5 + y**-1 + z**-1.5) ** 2),  # Example 3
    "sin(u) cos(u)": (1, lambda u: np.sin(u) * np.cos(u)),  # (5.54), Example 4 Part A
    # (5.56) prints u/(1 + u3): read as u/(1 + u²), since u/(1 + u³) has a pole at u = −1, inside
    # the range Table 5.14's sets cover (means −0.975 … 0.963), where no four Gaussians fit it.
    "u/(1+u^2)": (1, lambda u: u / (1 + u**2)),  # Example 4 Part B
    "1/(1+u^2)": (1, lambda u: 1 / (1 + u**2)),  # f of (5.57), Example 5
    "exp(-u^2)": (1, lambda u: np.exp(-(u**2))),  # g of (5.57), Example 5
}


@dataclasses.dataclass(frozen=True)
class System:
    """Which system a row of a study is: whose (``ours``: our fit and design; ``thesis``: the
    thesis's printed sets, consequents by (5.44)) and which type (``T1`` or ``IT2``)."""

    origin: str
    kind: str

    @property
    def owner(self) -> str:
        """How a report names the origin: ``ours`` or ``thesis's sets``."""
        return "ours" if self.origin == "ours" else "thesis's sets"

    def __str__(self) -> str:
        return f"{self.owner}, {self.kind}"


OURS_T1, OURS_IT2 = System("ours", "T1"), System("ours", "IT2")
THESIS_T1, THESIS_IT2 = System("thesis", "T1"), System("thesis", "IT2")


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
    """One function's designs and indices: ``systems`` maps each :class:`System` to (rule base,
    m, n, e), ``r`` the same keys to R per ΔY_des per input."""

    x: np.ndarray
    """The sampling points (P, n)."""
    design: RobustDesign
    systems: dict[System, tuple[RuleBase, float, float, float]]
    r: dict[System, list[np.ndarray]]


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
        OURS_T1: (t1.base, 1.0, 0.0, t1.error),
        OURS_IT2: (design.it2.base, design.it2.m, design.it2.n, design.it2.error),
    }
    if example.published is not None:
        systems[THESIS_T1] = _published(example, x, y, True)
        systems[THESIS_IT2] = _published(example, x, y, False)
    r = {
        name: [robustness_index(allowable_deviations(base, m, n, x, d, *caps), d) for d in example.dy_des]
        for name, (base, m, n, _) in systems.items()
    }
    return Study(x, design, systems, r)


def _width_ratios(example: FunctionExample, design: RobustDesign) -> dict[System, str]:
    """σ_l/σ and σ_u/σ of the IT2 rows against their T1 widths, as 'low–high' ranges."""

    def span(ratio) -> str:
        low, high = float(np.min(ratio)), float(np.max(ratio))
        return f"{low:.3f}" if np.isclose(low, high, rtol=1e-3) else f"{low:.3f}–{high:.3f}"

    t1 = design.t1.sigma_lower
    shown = {OURS_IT2: (span(design.it2.sigma_lower / t1), span(design.it2.sigma_upper / t1))}
    if example.published is not None:
        inputs = example.published.inputs
        sigma = np.concatenate([i.sigma for i in inputs])
        shown[THESIS_IT2] = tuple(
            span(np.concatenate([getattr(i, side) for i in inputs]) / sigma) for side in ("sigma_lower", "sigma_upper")
        )
    return {name: f"{low} | {high}" for name, (low, high) in shown.items()}


def sets_table(example: FunctionExample, design: RobustDesign) -> list[str]:
    """Our designed sets beside the thesis's MF table: per input, μ and σ of T1, σ_l and σ_u of IT2."""
    lines = []
    for j in range(len(example.domain)):
        rows = {
            "ours, T1 μ": design.t1.means[j],
            "ours, T1 σ": design.t1.sigma_lower[j],
            "ours, IT2 σ_l": design.it2.sigma_lower[j],
            "ours, IT2 σ_u": design.it2.sigma_upper[j],
        }
        if example.published is not None:
            sets = example.published.inputs[j]
            rows |= {"thesis μ": sets.mean, "thesis σ": sets.sigma, "thesis σ_l": sets.sigma_lower}
            rows |= {"thesis σ_u": sets.sigma_upper}
        k = max(len(v) for v in rows.values())
        lines += [
            f"Sets on input {j + 1} (MF1 … MF{k}):",
            "",
            "| | " + " | ".join(f"MF{i + 1}" for i in range(k)) + " |",
        ]
        lines.append("|---" * (k + 1) + "|")
        lines += [f"| {name} | " + " | ".join(f"{v:.4f}" for v in values) + " |" for name, values in rows.items()]
        lines.append("")
    return lines


def report(example: FunctionExample, result: Study) -> str:
    """The analogue of the example's tables (Tables 5.2–5.20): our systems and the thesis's sets
    side by side with the printed numbers."""
    k = len(example.domain)
    lines = [f"## {example.title or example.name}", ""]
    lines += [
        f"y = {example.function}, {example.points} points drawn from {[list(d) for d in example.domain]} "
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
    lines += sets_table(example, result.design)

    def rpis(a, b) -> str:
        return ", ".join(f"{rpi(u, v) + 0.0:.2f} %" for u, v in zip(a, b))

    r, e = result.r, {name: row[3] for name, row in result.systems.items()}
    lines.append(
        f"Our design: (5.46) chooses {result.design.chosen}; RPI (5.48) at the first ΔY_des = "
        f"{rpis(r[OURS_T1][0], r[OURS_IT2][0])}, EPI (5.47) = {epi(e[OURS_T1], e[OURS_IT2]):.2f} %."
    )
    if example.published is not None:
        t1, it2 = THESIS_T1, THESIS_IT2
        lines.append(f"The thesis's sets: RPI = {rpis(r[t1][0], r[it2][0])}, EPI = {epi(e[t1], e[it2]):.2f} %.")
    if k == 1 and example.alpha >= max(example.dy_des) and example.beta >= max(example.dy_des):
        # One input: the allowance at a point is ΔY_des/|ŷ′|, so R → 1/max|f′| as ŷ → f (an
        # oracle from the true function, by central differences at the sampling points).
        # Over the domain (a grid of 10⁶ intervals), 1/max|f′| is the R of an exact fit on points
        # that cover it.
        f, h = FUNCTIONS[example.function][1], 1e-6
        slope = np.max(np.abs(f(result.x[:, 0] + h) - f(result.x[:, 0] - h)) / (2 * h))
        grid = np.linspace(*example.domain[0], 1_000_001)
        steepest = np.max(np.abs(f(grid + h) - f(grid - h)) / (2 * h))
        lines.append(
            f"The true f gives 1/max|f′| over the points = {1 / slope:.4f}, the R an exact fit approaches; "
            f"over the domain {1 / steepest:.4f}."
        )
    t = example.thesis
    printed = table(t.table) if t.table else None
    if t.r_t1 and t.r_it2:
        shown = lambda rows: "; ".join("(" + ", ".join(f"{v:g}" for v in row) + ")" for row in rows)  # noqa: E731
        quoted = ", ".join(f"{i.rpi} %" for i in indices(printed.what)[:k]) if printed else "–"
        lines.append(
            f"The thesis prints R_T1 = {shown(t.r_t1)}, R_IT2 = {shown(t.r_it2)}; RPI at the first: {quoted} "
            f"(recomputed from the printed R: {rpis(t.r_t1[0], t.r_it2[0])})."
        )
    if t.e_t1 and t.e_it2:
        lines.append(
            "The thesis prints e per ΔY_des: T1 "
            + ", ".join(f"{v:g}" for v in t.e_t1)
            + "; IT2 "
            + ", ".join(f"{v:g}" for v in t.e_it2)
            + (f"; EPI {', '.join(f'{v} %' for v in printed.epi)}" if printed else "")
            + "."
        )
    return "\n".join(lines)


def resampled(example: FunctionExample) -> dict[str, np.ndarray]:
    """The thesis's sets, consequents by (5.44), on ``resample.seeds`` draws of ``resample.points``
    points: e and R (at the first ΔY_des, first input) of T1 and IT2 per draw."""
    if example.published is None or example.resample is None:
        raise ValueError(f"{example.name}: resampling needs published sets and a resample block")
    caps, d = ([example.alpha], [example.beta]), min(example.dy_des)
    out: dict[str, list[float]] = {"e_T1": [], "R_T1": [], "e_IT2": [], "R_IT2": []}
    for seed in range(example.resample.seeds):
        draw = example.model_copy(update={"points": example.resample.points, "seed": seed})
        x, y = data(draw)
        for kind, type1 in (("T1", True), ("IT2", False)):
            base, m, n, e = _published(draw, x, y, type1)
            out[f"e_{kind}"].append(e)
            out[f"R_{kind}"].append(float(robustness_index(allowable_deviations(base, m, n, x, d, *caps), d)[0]))
    return {k: np.array(v) for k, v in out.items()}


def resample_report(example: FunctionExample, found: dict[str, np.ndarray]) -> str:
    """Each printed value of the resample table against our 95 % range (2.5–97.5th percentiles) of
    ``found`` (:func:`resampled`)."""
    printed = table(example.resample.table)
    (index,) = indices(printed.what)
    quoted = {"e_T1": printed.e_t1, "e_IT2": printed.e_it2, "R_T1": (index.r_t1,), "R_IT2": (index.r_it2,)}
    lines = [
        f"The thesis's sets on {example.resample.seeds} draws of {example.resample.points} points (seeds 0 … "
        f"{example.resample.seeds - 1}), against Table {printed.table} (its e per ΔY_des, its R):",
        "",
        "| quantity | ours: 2.5 % | median | 97.5 % | printed | printed within |",
        "|---|---|---|---|---|---|",
    ]
    for name, values in found.items():
        low, mid, high = np.percentile(values, [2.5, 50, 97.5])
        inside = sum(low <= float(v) <= high for v in quoted[name])
        lines.append(
            f"| {name} | {low:.4f} | {mid:.4f} | {high:.4f} | {', '.join(quoted[name])} | "
            f"{inside} of {len(quoted[name])} |"
        )
    return "\n".join(lines)


@dataclasses.dataclass(frozen=True)
class FunctionResult:
    """A function-approximation example run: its study and, with a resample block, the draws."""

    example: FunctionExample
    study: Study
    resampled: dict[str, np.ndarray] | None

    def markdown(self) -> str:
        """The example's tables beside the thesis's (Tables 5.1–5.10), as markdown."""
        text = report(self.example, self.study)
        return text + ("\n\n" + resample_report(self.example, self.resampled) if self.resampled is not None else "")

    def plot(self, directory: Path) -> list[Path]:
        """The allowances per point (and, with one input, the fits) in ``directory``."""
        return [function_figure(self.example, self.study, directory, FUNCTIONS[self.example.function][1])]


def analyse(example: FunctionExample) -> FunctionResult:
    """Run a function-approximation example."""
    return FunctionResult(example, study(example), resampled(example) if example.resample is not None else None)


@dataclasses.dataclass(frozen=True)
class Identification:
    """Examples 4–5: each unknown function's study; the plant's true response y (N + 1,); per
    system its model's response ŷ at δ = 0 and at each deviation (1 + deviations, N + 1), and
    e, the RMS of y − ŷ over k = 1 … N, per δ (δ = 0: the identification error alone)."""

    studies: list[Study]
    truth: np.ndarray
    responses: dict[System, np.ndarray]
    errors: dict[System, list[float]]


def identify(example: PlantExample) -> Identification:
    """Each unknown function's study, then the plant simulated with the true functions and with
    each system's models fed the deviated inputs u(k)(1 + δ)."""
    if example.plant not in PLANTS:
        raise ValueError(f"plant {example.plant!r} is not one of {sorted(PLANTS)}")
    plant = PLANTS[example.plant]
    if plant.functions != len(example.functions):
        raise ValueError(
            f"plant {example.plant!r} has {plant.functions} unknown functions, got {len(example.functions)}"
        )
    studies = [study(f) for f in example.functions]
    u = [sinusoid(s.offset, s.amplitude, s.period, example.steps) for s in example.inputs]
    truth = respond(plant, [FUNCTIONS[f.function][1](uj) for f, uj in zip(example.functions, u)], example.y0)
    names = [name for name in studies[0].systems if all(name in st.systems for st in studies)]
    responses, errors = {}, {}
    for name in names:
        models = [FuzzySystem(base, "tsk5", m=m, n=n) for base, m, n, _ in (st.systems[name] for st in studies)]
        responses[name] = np.array(
            [
                respond(plant, [f.evaluate((uj * (1 + delta))[:, None]) for f, uj in zip(models, u)], example.y0)
                for delta in [0.0, *example.deviations]
            ]
        )
        errors[name] = [float(v) for v in np.sqrt(np.mean((truth[1:] - responses[name][:, 1:]) ** 2, axis=1))]
    return Identification(studies, truth, responses, errors)


@dataclasses.dataclass(frozen=True)
class PlantResult:
    """An identification example run (Examples 4–5)."""

    example: PlantExample
    found: Identification

    def markdown(self) -> str:
        """Every function's report, then the deviated-input table (Tables 5.11–5.21), as markdown."""
        return _plant_markdown(self.example, self.found)

    def plot(self, directory: Path) -> list[Path]:
        """Each function's allowances and the plant's responses in ``directory``."""
        example, studies = self.example, self.found.studies
        paths = [
            function_figure(f, st, directory, FUNCTIONS[f.function][1], f"{example.name}_{f.name}")
            for f, st in zip(example.functions, studies)
        ]
        return paths + [plant_figure(example, self.found, directory)]


def analyse_plant(example: PlantExample) -> PlantResult:
    """Run an identification example."""
    return PlantResult(example, identify(example))


def _plant_markdown(example: PlantExample, found: Identification) -> str:
    studies, errors = found.studies, found.errors
    parts = [report(f, st) for f, st in zip(example.functions, studies)]
    heads = " | ".join(f"e at δ = {d:g}" for d in [0.0, *example.deviations])
    lines = [
        f"## {example.title or example.name}: the plant with deviated inputs",
        "",
        f"y(k+1) = {example.plant}, k = 0 … {example.steps - 1}, y(0) = {example.y0:g}; inputs "
        + ", ".join(f"{s.offset:g} + {s.amplitude:g} sin(2πk/{s.period:g})" for s in example.inputs)
        + ", each fed to its fuzzy model as u(k)(1 + δ). e: RMS of y − ŷ over k = 1 … N.",
        "",
        f"| system | {heads} |",
        "|---|" + "---|" * (len(example.deviations) + 1),
    ]
    lines += [f"| {name} | " + " | ".join(f"{v:.4g}" for v in row) + " |" for name, row in errors.items()]
    t = example.thesis
    if t.e_t1 and t.e_it2:
        lines.append("| thesis, T1 | – | " + " | ".join(f"{v:g}" for v in t.e_t1) + " |")
        lines.append("| thesis, IT2 | – | " + " | ".join(f"{v:g}" for v in t.e_it2) + " |")
    lines.append("")
    pairs = [(t1, it2) for t1, it2 in ((OURS_T1, OURS_IT2), (THESIS_T1, THESIS_IT2)) if it2 in errors]
    for t1, it2 in pairs:
        shown = ", ".join(f"{epi(a, b):.2f} %" for a, b in zip(errors[t1][1:], errors[it2][1:]))
        lines.append(f"EPI (5.47) of {t1.owner} per δ: {shown}.")
    if t.table:
        recomputed = ", ".join(f"{epi(a, b):.2f} %" for a, b in zip(t.e_t1, t.e_it2))
        quoted = ", ".join(f"{v} %" for v in table(t.table).epi)
        lines.append(f"The thesis prints EPI: {quoted} (recomputed from its printed e: {recomputed}).")
    return "\n\n".join(parts + ["\n".join(lines)])


def analyse_example(example: FunctionExample | PlantExample) -> FunctionResult | PlantResult:
    """Either example's analysis: :func:`analyse_plant` for an identification example, else
    :func:`analyse`: the robustness kind's driver.

    Parameters
    ----------
    example
        The validated example.
    """
    return analyse_plant(example) if isinstance(example, PlantExample) else analyse(example)


def check_example(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check of a robustness config: a summary line."""
    example = load_config("robustness", path, overrides, plugins)
    return f"{type(example).__name__} {example.name}", []
