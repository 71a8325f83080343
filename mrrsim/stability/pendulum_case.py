"""Run Example 1 case b: the certificates at (m′, n′), the thesis's P checked, falsification,
and Table 3.2's transients beside the thesis's, with the responses of Figs. 3.6–3.7."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from mrrsim.config.stability import PendulumCase
from mrrsim.stability.lmi import Certificate, Falsification, check, solve
from mrrsim.stability.mimo import TsLoop, continuous_lmis, falsify_continuous, reduced_set, vertex_set
from mrrsim.stability.pendulum import HALF_PI, Pendulum, Response, memberships, respond, ts_control

CONTROLLERS = ("linear", "T1", "nonlinear", "IT2")


@dataclasses.dataclass
class PendulumReport:
    case: PendulumCase
    reduced: Certificate
    vertex: Certificate
    thesis_P_reduced: Certificate | None
    thesis_P_vertex: Certificate | None
    falsified: dict[str, Falsification]
    responses: dict[str, list[Response]]


def analyse(case: PendulumCase) -> PendulumReport:
    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    reduced_lmis = continuous_lmis(reduced_set(loop, case.mp, case.np_))
    vertex_lmis = continuous_lmis(vertex_set(loop, case.mp, case.np_))
    reduced, vertex = solve(reduced_lmis, loop.order), solve(vertex_lmis, loop.order)
    P_t = None if case.thesis_P is None else np.array(case.thesis_P)
    rng = np.random.default_rng(case.seed)
    box = np.array([[-HALF_PI, HALF_PI], [-3.0, 3.0]])

    def own_weights(x):
        plant = memberships(x[0], 0.0)[0]  # the T1 plant model's sets
        lower, upper = memberships(x[0], case.spread)
        return plant, lower, upper

    falsified = {}
    for label, cert in (("reduced-set P", reduced), ("vertex P", vertex), ("thesis P", None)):
        P = P_t if cert is None else cert.P
        if P is None or (cert is not None and not cert.feasible):
            continue
        falsified[f"{label}, random weights"] = falsify_continuous(loop, P, case.mp, case.np_, box, rng)
        falsified[f"{label}, the MFs' weights"] = falsify_continuous(loop, P, case.mp, case.np_, box, rng, own_weights)
    plant, F = Pendulum(), np.array(case.F)
    controls = {
        "linear": lambda x: float(F[0] @ x),
        "T1": ts_control(F, 1.0, 0.0, 0.0),
        "nonlinear": lambda x: plant.nonlinear_control(x, case.e1, case.e2),
        "IT2": ts_control(F, case.mp, case.np_, case.spread),
    }
    responses = {
        name: [respond(plant, control, x0, case.duration) for x0 in case.initial_angles]
        for name, control in controls.items()
    }
    return PendulumReport(
        case,
        reduced,
        vertex,
        None if P_t is None else check(reduced_lmis, P_t),
        None if P_t is None else check(vertex_lmis, P_t),
        falsified,
        responses,
    )


def _matrix(P) -> str:
    return "–" if P is None else "[" + "; ".join(" ".join(f"{v:.4f}" for v in row) for row in P) + "]"


def _times(r: Response | None) -> str:
    if r is None:
        return "–"
    return "unstable" if not r.stable or r.rise is None else f"{r.rise:.2f} / {r.settling:.2f}"


def report_text(report: PendulumReport) -> str:
    case = report.case
    thesis_P = None if case.thesis_P is None else np.array(case.thesis_P)
    ours = report.reduced.P
    if ours is not None and thesis_P is not None:
        ours = ours * thesis_P[0, 0] / ours[0, 0]
    lines = [f"## {case.title or case.name}", "", f"m′ = {case.mp:g}, n′ = {case.np_:g}", ""]
    lines += [
        "| certificate | LMIs | feasible | P (scaled to the thesis's P₁₁) | thesis P (3.138) satisfies them |",
        "|---|---|---|---|---|",
    ]
    margin = lambda c: "–" if c is None else f"{c.status} (margin {min(c.margins.values()):.3g}, binding {c.binding})"  # noqa: E731
    lines.append(
        f"| thesis: reduced set H_t (3.114), (3.137) | {len(report.reduced.margins) - 1} | {report.reduced.status} | "
        f"{_matrix(ours)} | {margin(report.thesis_P_reduced)} |"
    )
    vx = report.vertex.P if report.vertex.feasible else None
    lines.append(
        f"| sound: all G_ijl, (3.137) | {len(report.vertex.margins) - 1 if report.vertex.margins else '–'} | {report.vertex.status} | "
        f"{_matrix(vx)} | {margin(report.thesis_P_vertex)} |"
    )
    lines += [
        "",
        f"Thesis P (3.138): {_matrix(thesis_P)}",
        "",
        "Falsification (V̇ = xᵀ(CᵀP + PC)x at random states, |x₁| < π/2, |x₂| < 3):",
        "",
    ]
    for name, f in report.falsified.items():
        verdict = "V̇ < 0 everywhere sampled" if f.passed else f"V̇ ≥ 0 at {f.violations}/{f.trajectories} samples"
        lines.append(f"- {name}: {verdict} (max V̇/V {f.worst_ratio:.3g})")
    if not report.vertex.feasible:
        lines.append(
            "- The sound condition certifies nothing here (a vertex G_ijl is itself unstable); that is no proof "
            "of instability: the responses below stay bounded."
        )
    thesis = {row.controller: row.times for row in case.thesis_table}
    header = " | ".join(f"x₁(0) = {x0:g}: ours t_r / t_s | thesis" for x0 in case.initial_angles)
    lines += ["", "Table 3.2, rise / settling times (s): rise 90 % → 10 % of x₁(0), settling into 2 % of x₁(0)", ""]
    lines += [f"| controller | {header} |", "|---" * (1 + 2 * len(case.initial_angles)) + "|"]
    for name in CONTROLLERS:
        cells = []
        for k, r in enumerate(report.responses[name]):
            t = thesis.get(name, [None] * len(case.initial_angles))[k] if name in thesis else None
            printed = "unstable" if name in thesis and t is None else ("–" if t is None else f"{t[0]:.2f} / {t[1]:.2f}")
            cells += [_times(r), printed]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_plots(report: PendulumReport, directory: Path) -> list[Path]:
    """Fig. 3.6 (the first initial angle) and Fig. 3.7 (all of them), x₁(t) per controller."""
    from mrrsim.record.figures import series_figure

    case, paths = report.case, []
    for k, x0 in enumerate(case.initial_angles):
        runs = {name: report.responses[name][k] for name in CONTROLLERS}
        t = max((r.t for r in runs.values()), key=len)
        paths.append(
            series_figure(
                directory / f"{case.name}_x1_{k + 1}.png",
                t,
                {name: r.x1 for name, r in runs.items()},
                f"{case.title or case.name}: x₁(0) = {x0:g} rad",
                "x₁ (rad)",
            )
        )
    return paths
