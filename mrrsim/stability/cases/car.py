"""Example 2, case study c: the model car of [141], backing to x₀ = x₁ = 0 from (π, 20) under
T1 and IT2 TS controllers with the steering limited to ±π/3, and the certificates (3.118).

The plant is the T1 TS model (3.139)–(3.140) itself, as the thesis keeps it: x(k+1) =
Σqᵢ(Aᵢx + bᵢu)/Σqᵢ, one step per second. Fig. 3.9's sets on x₀ are the triangles of
:func:`~mrrsim.stability.pendulum.memberships` with half-width π ("about 0", "about ±π").
The thesis prints H_t for m′ + n′ = 1 but not m′ and n′; the config takes m′ = n′ = 0.5.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from mrrsim.config.stability import TsCase
from mrrsim.fuzzy import tsk5
from mrrsim.stability.bounds import TuningBounds, bounds_table, tuning_bounds
from mrrsim.stability.mimo import TsLoop
from mrrsim.stability.pendulum import memberships
from mrrsim.stability.polytopic import PolytopicLoop
from mrrsim.stability.cases.ts import (
    Runs,
    TsCertificates,
    certificate_lines,
    certified,
    lyapunov_figure,
    lyapunov_lines,
    matrix_text,
    mf_loop,
)
from mrrsim.stability.weights import Weights

STATE_BOX = np.array([[-math.pi, math.pi], [-25.0, 25.0]])
"""x₀ (rad), x₁ (m): where the falsification samples and, widened on x₀, the certificates are checked."""


@dataclasses.dataclass
class CarRun:
    x: np.ndarray
    """States (steps + 1, 2): x₀ angle (rad), x₁ position (m)."""
    u: np.ndarray
    """Steering angles (steps,), rad, after the limit."""

    @property
    def overshoot(self) -> float:
        """How far x₁ went above its start, m."""
        return float(max(0.0, self.x[:, 1].max() - self.x[0, 1]))

    @property
    def undershoot(self) -> float:
        """How far x₁ went below 0, m."""
        return float(max(0.0, -self.x[:, 1].min()))

    @property
    def settling(self) -> int | None:
        """First step after which |x₁| stays within 2 % of |x₁(0)| and |x₀| within 2 % of π."""
        inside = (np.abs(self.x[:, 1]) <= 0.02 * abs(self.x[0, 1])) & (np.abs(self.x[:, 0]) <= 0.02 * math.pi)
        outside = np.flatnonzero(~inside)
        if not outside.size:
            return 0
        return int(outside[-1] + 1) if outside[-1] < len(inside) - 1 else None


def run(loop: TsLoop, case: TsCase, w: Weights, spread: float) -> CarRun:
    x = np.array(case.initial, dtype=float)
    xs, us = [x], []
    for _ in range(int(case.duration)):
        q = memberships(x[0], 0.0, math.pi)[0]
        lower, upper = memberships(x[0], spread, math.pi)
        u = tsk5(lower, upper, np.einsum("jpn,n->pj", loop.F, x), w.m_prime, w.n_prime)
        if case.steering_limit is not None:
            u = np.clip(u, -case.steering_limit, case.steering_limit)
        x = np.einsum("i,ink,k->n", q / q.sum(), loop.A, x) + np.einsum("i,inp,p->n", q / q.sum(), loop.b, u)
        xs.append(x)
        us.append(float(u[0]))
    return CarRun(np.array(xs), np.array(us))


@dataclasses.dataclass
class CarReport:
    case: TsCase
    certificates: TsCertificates
    runs: dict[str, CarRun]
    bounds: dict[str, TuningBounds]
    """The controller's m′, n′ bounds (3.94)–(3.97) at two tolerances (see mrrsim.stability.bounds)."""

    def markdown(self) -> str:
        """The certificates, bounds and the parking run beside the thesis's, as markdown."""
        case, c = self.case, self.certificates
        lines = [f"## {case.title or case.name}", ""]
        if self.bounds:
            lines += ["Bounds on m′, n′ (3.94)–(3.97) over the state box (see case a for the method):", ""]
            lines += bounds_table(self.bounds, case.thesis_bounds)
            lines.append("")
        lines += certificate_lines(c)
        lines += lyapunov_lines(self.lyapunov_runs())
        if case.steering_limit is not None:
            lines.append(
                f"(The runs limit the steering to ±{case.steering_limit:.4g} rad, which the certificate's loop (3.108) "
                "does not: where the limit acts, the runs are not that loop.)"
            )
        if case.thesis_H is not None:
            lines += ["", "H_t (3.142), ours against the thesis's:", ""]
            lines += ["| H | ours | thesis | max difference |", "|---|---|---|---|"]
            for name, printed in case.thesis_H.items():
                ours = c.H.get(name)
                diff = "–" if ours is None else f"{np.abs(ours - np.array(printed)).max():.4f}"
                lines.append(f"| {name} | {matrix_text(ours)} | {matrix_text(np.array(printed))} | {diff} |")
        if c.thesis_P is not None:
            lines += ["", "HᵀPH − P with the thesis's P (3.144):", ""]
            for name, H in c.H.items():
                lines.append(f"- {name}: {matrix_text(H.T @ c.thesis_P @ H - c.thesis_P, 3)}")
        lines += [
            "",
            "| controller | overshoot of x₁ (m) | undershoot of x₁ (m) | settling step (2 %) | peak steering (rad) |",
            "|---|---|---|---|---|",
        ]
        for name, r in self.runs.items():
            settle = "not settled" if r.settling is None else str(r.settling)
            lines.append(f"| {name} | {r.overshoot:.3f} | {r.undershoot:.3f} | {settle} | {np.abs(r.u).max():.3f} |")
        lines.append("")
        lines.append("The thesis (Figs. 3.10–3.12) reports less overshoot, faster settling and no undershoot for IT2.")
        return "\n".join(lines)

    def lyapunov_runs(self) -> Runs:
        """Both controllers' runs, states (steps + 1, 2), each with its loop's families."""
        c = self.certificates
        return {"IT2": (self.runs["IT2"].x, c.families), "T1": (self.runs["T1"].x, c.t1_families)}

    def plot(self, directory: Path) -> list[Path]:
        """Figs. 3.10–3.12: position x₁, angle x₀ and steering u of both controllers, and the
        certificates' V along both runs."""
        from mrrsim.plots import series_figure

        case, runs = self.case, self.runs
        k = np.arange(len(next(iter(runs.values())).x), dtype=float)
        title = case.title or case.name
        V = lyapunov_figure(directory / f"{case.name}_V.png", k, self.lyapunov_runs(), title, "k (s)")
        return V + [
            series_figure(
                directory / f"{case.name}_x1.png", k, {n: r.x[:, 1] for n, r in runs.items()}, title, "x₁ (m)", "k (s)"
            ),
            series_figure(
                directory / f"{case.name}_x0.png",
                k,
                {n: r.x[:, 0] for n, r in runs.items()},
                title,
                "x₀ (rad)",
                "k (s)",
            ),
            series_figure(
                directory / f"{case.name}_u.png", k[:-1], {n: r.u for n, r in runs.items()}, title, "u (rad)", "k (s)"
            ),
        ]


def weighted_loop(case: TsCase) -> PolytopicLoop:
    """(3.108) with Fig. 3.9's sets on x₀ (constant beyond (1 + spread)·π), unsaturated: what the
    certificate families certify. Of ``t1_case(case)``: the T1 controller's loop."""

    def firing(z: np.ndarray) -> list[np.ndarray]:
        return [memberships(z[:, 0], 0.0, math.pi)[0], *memberships(z[:, 0], case.spread, math.pi)]

    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    w = Weights(m_prime=case.m_prime, n_prime=case.n_prime)
    return mf_loop(case.name, loop, w, firing, (1 + case.spread) * math.pi, False, case.spread == 0)


def analyse(case: TsCase) -> CarReport:
    loop, it2, certificates = certified(case, STATE_BOX, weighted_loop)
    runs = {"T1": run(loop, case, Weights(), 0.0), "IT2": run(loop, case, it2, case.spread)}
    bounds = {}
    if case.state_box is not None:
        gains = loop.F[:, 0, :]  # one input: the rule outputs are u^j = f^j·x
        for tol in (0.01, 0.05):
            bounds[f"controller, tol {tol:.0%}"] = tuning_bounds(
                gains, lambda x: memberships(x[0], case.spread, math.pi), np.array(case.state_box), tol=tol
            )
    return CarReport(case, certificates, runs, bounds)
