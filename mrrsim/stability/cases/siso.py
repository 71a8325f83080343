"""Run a SISO stability case (Sec. 3.3, Example 1 case a): both certificates at the thesis's
tunings and over a grid of (m′, n′), the thesis's own P checked against each, falsification
beside every certificate, every registered certificate family at each tuning, and the responses
of Fig. 3.3."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from mrrsim.config.stability import IT2Gaussian, SisoStabilityCase
from mrrsim.fuzzy import IntervalSet, gaussian_uncertain_std, normalised_firing
from mrrsim.stability.bounds import TuningBounds, bounds_table, inside, tuning_bounds
from mrrsim.stability.families import FamilyResult, certify_loop, family_lines
from mrrsim.stability.lmi import Certificate, Falsification, check, solve
from mrrsim.stability.polytopic import Factor, PolytopicLoop
from mrrsim.stability.siso import SisoLoop, TuningSearch, thesis_closed_loop, thesis_lmis, vertex_lmis
from mrrsim.stability.siso import vertex_matrices as siso_vertices
from mrrsim.stability.siso_sim import SisoSets, falsify_rules, falsify_weights, simulate
from mrrsim.stability.weights import Weights


def _set(g: IT2Gaussian) -> IntervalSet:
    return gaussian_uncertain_std(g.mean, g.sigma_lower, g.sigma_upper)


def loop_and_sets(case: SisoStabilityCase) -> tuple[SisoLoop, SisoSets]:
    loop = SisoLoop(np.array(case.a), np.array(case.b), np.array(case.c))
    sets = SisoSets(
        plant=[[_set(g) for g in rule] for rule in case.plant_sets],
        controller=[[_set(g) for g in rule] for rule in case.controller_sets],
    )
    return loop, sets


def siso_loop(loop: SisoLoop, sets: SisoSets, w: Weights, box: tuple[float, float]) -> PolytopicLoop:
    """The loop's C(x) = Σ C_ijlq over the normalised f̲_i, f̄_j, v̲_l, v̄_q at the state
    (x(k), x(k−1)), four factors over the premise box ``box``², for the certificate families.
    The Gaussian sets never reach a constant value, so outside the box nothing is assumed."""
    C = siso_vertices(loop, w)
    shape = tuple(max(v[k] for v in C) + 1 for k in range(4))
    vertices = np.zeros(shape + (loop.order, loop.order))
    for v, matrix in C.items():
        vertices[v] = matrix
    factors = tuple(Factor(name, name) for name in ("plant f̲", "plant f̄", "controller v̲", "controller v̄"))

    def weights(z: np.ndarray) -> list[np.ndarray]:
        firing = (*sets.plant_rules.firing_interval(z), *sets.controller_rules.firing_interval(z))
        return [normalised_firing(f, factor.name) for f, factor in zip(firing, factors)]

    premise = tuple(range(loop.order))
    return PolytopicLoop("case a", vertices, factors, weights, premise, np.array([box] * loop.order), False, prefix="C")


@dataclasses.dataclass
class TuningResult:
    weights: Weights
    thesis: Certificate
    """(3.85)–(3.87) solved."""
    vertex: Certificate
    """The loop's vertex LMIs solved."""
    thesis_P_thesis: Certificate | None
    """The thesis's printed P against (3.85)–(3.87)."""
    thesis_P_vertex: Certificate | None
    """The thesis's printed P against the vertex LMIs."""
    falsified_thesis_form: Falsification | None
    """The (3.85)–(3.87) P on (3.69)'s loop, with random weights."""
    falsified_thesis_on_loop: Falsification | None
    """The same P on the loop itself, with random weights."""
    falsified_vertex: Falsification | None
    """The vertex P on the loop itself, with random weights, and on the rules' own loop."""
    falsified_rules: Falsification | None
    loop: PolytopicLoop
    families: dict[str, FamilyResult]
    """Every registered certificate family on the loop with the case's sets."""


def ise(x: np.ndarray) -> float:
    """Algorithm 2's transient criterion: the sum of squared outputs Σx(k)² of the response."""
    return float(np.sum(np.square(x)))


def algorithm2(
    loop: SisoLoop, sets: SisoSets, case: SisoStabilityCase, certificate: str, grid_mp: np.ndarray, grid_np: np.ndarray
) -> tuple[np.ndarray, tuple[float, float, float] | None]:
    """Algorithm 2 over a uniform grid (not the thesis's 5 % geometric steps, which never pass
    through a negative bound): feasibility of ``certificate`` at every (m′, n′), one DPP problem
    re-solved, and the feasible point of least :func:`ise` from ``case.history``. Returns the
    feasibility map (n′ rows, m′ columns) and (m′, n′, ISE), or None if nothing is feasible."""
    plant = Weights(case.m, case.n)
    search = TuningSearch(loop, plant, certificate)
    feasible = np.array([[search.solve(m_p, n_p).feasible for m_p in grid_mp] for n_p in grid_np])
    scored = [
        (float(m_p), float(n_p), ise(simulate(loop, sets, plant.controller(m_p, n_p), case.history, case.steps)))
        for r, n_p in enumerate(grid_np)
        for k, m_p in enumerate(grid_mp)
        if feasible[r, k]
    ]
    return feasible, (min(scored, key=lambda item: item[2]) if scored else None)


@dataclasses.dataclass
class SisoReport:
    case: SisoStabilityCase
    bounds: dict[str, TuningBounds]
    """"controller" / "plant" at each exclusion tolerance, e.g. "controller, tol 1 %"."""
    tunings: list[TuningResult]
    grid_mp: np.ndarray | None
    grid_np: np.ndarray | None
    grid_thesis: np.ndarray | None
    """Feasible under (3.85)–(3.87), (n′ points, m′ points)."""
    grid_vertex: np.ndarray | None
    choice: dict[str, tuple[float, float, float]]
    """Algorithm 2's choice per certificate: (m′, n′, ISE) of the feasible point of least ISE."""
    responses: dict[str, np.ndarray]

    def markdown(self) -> str:
        """Table 3.1 beside ours, the thesis's P under both sets of LMIs, falsification, the grid."""
        case = self.case
        lines = [
            f"## {case.title or case.name}",
            "",
            f"m = {case.m:g}, n = {case.n:g}; states in {list(case.state_box)}",
            "",
        ]
        lines += [
            "Bounds (3.94)–(3.97) and (3.38)–(3.41), by Proposition 1 over a 41-point grid per state; points where Y̲ or Ȳ "
            "is within tol of 0 (of the largest rule output) are left out, since g₁, g₂ ∝ 1/Y there:",
            "",
            *bounds_table(self.bounds, case.thesis_bounds),
        ]
        notes = self._outside_bounds()
        lines += ["", *notes, ""] if notes else [""]
        lines += [
            "| m′ | n′ | thesis P (Table 3.1) | (3.85)–(3.87) feasible | our P, scaled to the thesis's P₁₁ | thesis P in (3.85)–(3.87) | loop's vertex LMIs | thesis P in the vertex LMIs |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for t, point in zip(self.tunings, case.tuning):
            P_t = None if point.thesis_P is None else np.array(point.thesis_P)
            ours = t.thesis.P
            if ours is not None and P_t is not None:
                ours = ours * (P_t[0, 0] / ours[0, 0])
            lines.append(
                f"| {t.weights.m_prime:g} | {t.weights.n_prime:g} | {_matrix(P_t)} | {t.thesis.status} | {_matrix(ours)} | "
                f"{_verdict(t.thesis_P_thesis)} | {t.vertex.status} | {_verdict(t.thesis_P_vertex)} |"
            )
        lines += [
            "",
            "Falsification (random initial states in the box; random firing strengths redrawn every step):",
            "",
        ]
        lines += [
            "| m′ | n′ | (3.85)–(3.87) P on (3.69)'s loop | same P on the loop itself | vertex P on the loop itself | vertex P on the rules' loop |",
            "|---|---|---|---|---|---|",
        ]
        for t in self.tunings:
            lines.append(
                f"| {t.weights.m_prime:g} | {t.weights.n_prime:g} | {_falsified(t.falsified_thesis_form)} | {_falsified(t.falsified_thesis_on_loop)} | "
                f"{_falsified(t.falsified_vertex)} | {_falsified(t.falsified_rules)} |"
            )
        box = np.array([case.state_box] * len(case.history))
        for t in self.tunings:
            lines += ["", f"At m′ = {t.weights.m_prime:g}, n′ = {t.weights.n_prime:g}:", ""]
            lines += family_lines(t.families, t.loop, box)
        return "\n".join(lines + self._grid_lines())

    def _outside_bounds(self) -> list[str]:
        """A note for each tuning of the thesis's table outside our bounds on m′, n′."""
        notes = []
        for point in self.case.tuning:
            outside = [
                n
                for n, b in self.bounds.items()
                if n.startswith("controller") and not inside(b, point.m_prime, point.n_prime)
            ]
            if outside:
                notes.append(
                    f"- (m′, n′) = ({point.m_prime:g}, {point.n_prime:g}) lies outside our bounds ({', '.join(outside)})."
                )
        return notes

    def _grid_lines(self) -> list[str]:
        """Algorithm 2 over the grid: where each certificate is feasible, and its choice."""
        if self.grid_thesis is None:
            return []
        total = self.grid_thesis.size
        lines = [
            "",
            f"Over a {len(self.grid_mp)} × {len(self.grid_np)} grid of m′ ∈ [{self.grid_mp[0]:g}, {self.grid_mp[-1]:g}], "
            f"n′ ∈ [{self.grid_np[0]:g}, {self.grid_np[-1]:g}]: (3.85)–(3.87) feasible at "
            f"{int(self.grid_thesis.sum())}/{total} points, the loop's vertex LMIs at {int(self.grid_vertex.sum())}/{total}; "
            f"both at {int((self.grid_thesis & self.grid_vertex).sum())}.",
        ]
        for name, (m_p, n_p, value) in self.choice.items():
            lines.append(
                f"- Algorithm 2 ({'(3.85)–(3.87)' if name == 'thesis' else 'vertex LMIs'}): the feasible point of least "
                f"Σx(k)² from the initial samples is m′ = {m_p:.3f}, n′ = {n_p:.3f} (Σx² = {value:.5f})."
            )
        return lines

    def plot(self, directory: Path) -> list[Path]:
        """Fig. 3.3's responses, and the certified (m′, n′) region under each certificate."""
        from mrrsim.plots import region_figure, series_figure

        case = self.case
        k = np.arange(1, len(next(iter(self.responses.values()))) + 1, dtype=float)
        paths = [
            series_figure(directory / f"{case.name}_response.png", k, self.responses, case.title or case.name, "x(k)")
        ]
        if self.grid_thesis is not None:
            paths.append(
                region_figure(
                    directory / f"{case.name}_certified.png",
                    self.grid_mp,
                    self.grid_np,
                    {"(3.85)–(3.87)": self.grid_thesis, "vertex LMIs of the loop": self.grid_vertex},
                    "m′",
                    "n′",
                    f"(m′, n′) certified: {case.name}",
                )
            )
        return paths


def analyse(case: SisoStabilityCase) -> SisoReport:
    loop, sets = loop_and_sets(case)
    plant, box = Weights(case.m, case.n), case.state_box
    rng, runs = np.random.default_rng(case.seed), case.trajectories
    tunings = []
    for point in case.tuning:
        w = plant.controller(point.m_prime, point.n_prime)
        th_lmis, vx_lmis = thesis_lmis(loop, w), vertex_lmis(loop, w)
        weighted = siso_loop(loop, sets, w, tuple(box))
        families = certify_loop(weighted, np.array([box] * loop.order), rng)
        thesis, vertex = solve(th_lmis, loop.order), families["vertex"].final.certificate
        P_t = None if point.thesis_P is None else np.array(point.thesis_P)
        tunings.append(
            TuningResult(
                w,
                thesis,
                vertex,
                None if P_t is None else check(th_lmis, P_t),
                None if P_t is None else check(vx_lmis, P_t),
                falsify_weights(loop, thesis.P, w, box, rng, form=thesis_closed_loop, trajectories=runs)
                if thesis.feasible
                else None,
                falsify_weights(loop, thesis.P, w, box, rng, trajectories=runs) if thesis.feasible else None,
                falsify_weights(loop, vertex.P, w, box, rng, trajectories=runs) if vertex.feasible else None,
                falsify_rules(loop, sets, vertex.P, w, box, rng, trajectories=max(1, runs // 4))
                if vertex.feasible
                else None,
                weighted,
                families,
            )
        )
    bounds = {}
    states = np.array([box] * loop.order)
    for tol in (0.01, 0.05):
        for name, coefficients, rules in (
            ("controller", loop.c, sets.controller_rules),
            ("plant", loop.a, sets.plant_rules),
        ):
            bounds[f"{name}, tol {tol:.0%}"] = tuning_bounds(coefficients, rules.firing_interval, states, tol=tol)
    grid_mp = grid_np = grid_thesis = grid_vertex = None
    choice = {}
    if case.grid is not None:
        grid_mp = np.linspace(*case.grid.m_prime, case.grid.points)
        grid_np = np.linspace(*case.grid.n_prime, case.grid.points)
        found = {}
        for name in ("thesis", "vertex"):
            found[name], best = algorithm2(loop, sets, case, name, grid_mp, grid_np)
            if best is not None:
                choice[name] = best
        grid_thesis, grid_vertex = found["thesis"], found["vertex"]
    responses = {
        f"m′ = {p.m_prime:g}, n′ = {p.n_prime:g}": simulate(
            loop, sets, plant.controller(p.m_prime, p.n_prime), case.history, case.steps
        )
        for p in case.tuning
    }
    return SisoReport(case, bounds, tunings, grid_mp, grid_np, grid_thesis, grid_vertex, choice, responses)


def _matrix(P: np.ndarray | None) -> str:
    if P is None:
        return "–"
    return "[" + "; ".join(" ".join(f"{v:.3f}" for v in row) for row in P) + "]"


def _verdict(c: Certificate | None) -> str:
    if c is None:
        return "–"
    margin = min(c.margins.values()) if c.margins else float("nan")
    return f"{c.status} (margin {margin:.3g}, binding {c.binding})" if c.margins else c.status


def _falsified(f: Falsification | None) -> str:
    if f is None:
        return "–"
    verdict = "V fell at every step" if f.passed else f"V rose at {f.violations} steps"
    return f"{verdict} (max V⁺/V {f.worst_ratio:.3f}, {f.trajectories} runs × {f.steps} steps)"
