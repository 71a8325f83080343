"""Run Example 1 case b: the certificates at (m′, n′), the thesis's P checked, falsification,
and Table 3.2's transients beside the thesis's, with the responses of Figs. 3.6–3.7."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from mrrsim.config.stability import PendulumCase
from mrrsim.stability.mimo import TsLoop
from mrrsim.stability.pendulum import HALF_PI, Pendulum, Response, memberships, responses, ts_control
from mrrsim.stability.ts_case import TsCertificates, certificate_lines, certify
from mrrsim.stability.weights import Weights

CONTROLLERS = ("linear", "T1", "nonlinear", "IT2")


@dataclasses.dataclass
class PendulumReport:
    case: PendulumCase
    certificates: TsCertificates
    responses: dict[str, list[Response]]
    sweep: dict[str, list[bool]]
    """Per controller, whether it settles from each of ``sweep_angles(case)``."""

    def markdown(self) -> str:
        """The certificates, Table 3.2 beside the thesis's and the sweep of Fig. 3.7's claim, as markdown."""
        case = self.case
        lines = [f"## {case.title or case.name}", ""] + certificate_lines(self.certificates)
        thesis = {row.controller: row.times for row in case.thesis_table}
        header = " | ".join(f"x₁(0) = {x0:g}: ours t_r / t_s | thesis" for x0 in case.initial_angles)
        lines += ["", "Table 3.2, rise / settling times (s): rise 90 % → 10 % of x₁(0), settling into 2 % of x₁(0)", ""]
        lines += [f"| controller | {header} |", "|---" * (1 + 2 * len(case.initial_angles)) + "|"]
        for name in CONTROLLERS:
            cells = []
            for k, r in enumerate(self.responses[name]):
                t = thesis.get(name, [None] * len(case.initial_angles))[k] if name in thesis else None
                printed = (
                    "unstable" if name in thesis and t is None else ("–" if t is None else f"{t[0]:.2f} / {t[1]:.2f}")
                )
                cells += [_times(r), printed]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        angles = sweep_angles(case)
        if len(angles):
            lines += [
                "",
                f"Fig. 3.7 claims the nonlinear, T1 and IT2 controllers stabilise every x₁(0) in (0, π/2); on "
                f"{len(angles)} angles evenly inside it ({angles[0]:.3f} … {angles[-1]:.3f} rad), settled within "
                f"{case.duration:g} s:",
                "",
            ]
            for name in CONTROLLERS:
                settled = self.sweep[name]
                failed = [f"{a:.3f}" for a, ok in zip(angles, settled) if not ok]
                lines.append(
                    f"- {name}: {sum(settled)} of {len(angles)}"
                    + (f" (not from {', '.join(failed)})" if failed else "")
                )
        return "\n".join(lines)

    def plot(self, directory: Path) -> list[Path]:
        """Fig. 3.6 (the first initial angle) and Fig. 3.7 (all of them), x₁(t) per controller."""
        from mrrsim.plots import series_figure

        case, paths = self.case, []
        for k, x0 in enumerate(case.initial_angles):
            runs = {name: self.responses[name][k] for name in CONTROLLERS}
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


def sweep_angles(case: PendulumCase) -> np.ndarray:
    """``case.angle_sweep`` initial angles evenly inside (0, π/2), rad."""
    return np.linspace(0.0, HALF_PI, case.angle_sweep + 2)[1:-1]


def analyse(case: PendulumCase) -> PendulumReport:
    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    P_t = None if case.thesis_P is None else np.array(case.thesis_P)
    box = np.array([[-HALF_PI, HALF_PI], [-3.0, 3.0]])

    def own_weights(x):
        plant = memberships(x[0], 0.0)[0]  # the T1 plant model's sets
        lower, upper = memberships(x[0], case.spread)
        return plant, lower, upper

    it2 = Weights(m_prime=case.m_prime, n_prime=case.n_prime)
    certificates = certify(loop, it2, P_t, True, box, np.random.default_rng(case.seed), own_weights)
    plant, F = Pendulum(), np.array(case.F)
    controls = {
        "linear": lambda x: F[0] @ x,
        "T1": ts_control(F, Weights(), 0.0),
        "nonlinear": lambda x: plant.nonlinear_control(x, case.e1, case.e2),
        "IT2": ts_control(F, it2, case.spread),
    }
    transients = {name: responses(plant, control, case.initial_angles, case.duration) for name, control in controls.items()}
    sweep = {
        name: [r.stable for r in responses(plant, control, sweep_angles(case), case.duration)]
        for name, control in controls.items()
    }
    return PendulumReport(case, certificates, transients, sweep)


def _times(r: Response | None) -> str:
    if r is None:
        return "–"
    return "unstable" if not r.stable or r.rise is None else f"{r.rise:.2f} / {r.settling:.2f}"
