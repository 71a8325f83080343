"""Run Example 1 case b: the certificates at (m′, n′), the thesis's P checked, falsification,
and Table 3.2's transients beside the thesis's, with the responses of Figs. 3.6–3.7."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from mrrsim.config.stability import PendulumCase
from mrrsim.stability.mimo import TsLoop
from mrrsim.stability.pendulum import HALF_PI, Pendulum, Response, memberships, responses, ts_control
from mrrsim.stability.polytopic import PolytopicLoop
from mrrsim.stability.cases.ts import (
    Runs,
    TsCertificates,
    certificate_lines,
    certified,
    lyapunov_figure,
    lyapunov_lines,
    mf_loop,
)
from mrrsim.stability.weights import Weights

CONTROLLERS = ("linear", "T1", "nonlinear", "IT2")
STATE_BOX = np.array([[-HALF_PI, HALF_PI], [-3.0, 3.0]])
"""x₁ (rad), x₂ (rad/s): where the falsification samples and, widened on x₁, the certificates are checked."""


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
        lines += lyapunov_lines(self.lyapunov_runs())
        lines.append(
            "(The runs are of the pendulum (3.131) itself, whose TS model (3.134) the certificate is of: a V "
            "that rises marks where the plant leaves its model, not a failed certificate.)"
        )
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

    def lyapunov_runs(self) -> Runs:
        """The IT2 and T1 controllers' runs from the thesis's initial angles, states (T, 2), each
        with its loop's families."""
        c, angles = self.certificates, self.case.initial_angles
        return {
            f"{name}, x₁(0) = {x0:g}": (np.c_[r.x1, r.x2], families)
            for name, families in (("IT2", c.families), ("T1", c.t1_families))
            for x0, r in zip(angles, self.responses[name])
        }

    def plot(self, directory: Path) -> list[Path]:
        """Fig. 3.6 (the first initial angle) and Fig. 3.7 (all of them), x₁(t) per controller, and
        the certificates' V along the IT2 and T1 runs."""
        from mrrsim.plots import series_figure

        case = self.case
        t = max((r.t for r in self.responses["IT2"] + self.responses["T1"]), key=len)
        paths = lyapunov_figure(directory / f"{case.name}_V.png", t, self.lyapunov_runs(), case.title or case.name)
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


def weighted_loop(case: PendulumCase) -> PolytopicLoop:
    """(3.108) with the T1 plant model's sets and the controller's IT2 sets on x₁ (constant beyond
    (1 + spread)·π/2): what the certificate families certify. Of ``t1_case(case)``: the T1
    controller's loop."""

    def firing(z: np.ndarray) -> list[np.ndarray]:
        return [memberships(z[:, 0], 0.0)[0], *memberships(z[:, 0], case.spread)]

    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    w = Weights(m_prime=case.m_prime, n_prime=case.n_prime)
    return mf_loop(case.name, loop, w, firing, (1 + case.spread) * HALF_PI, True, case.spread == 0)


def analyse(case: PendulumCase) -> PendulumReport:
    _, it2, certificates = certified(case, STATE_BOX, weighted_loop)
    plant, F = Pendulum(), np.array(case.F)
    controls = {
        "linear": lambda x: F[0] @ x,
        "T1": ts_control(F, Weights(), 0.0),
        "nonlinear": lambda x: plant.nonlinear_control(x, case.e1, case.e2),
        "IT2": ts_control(F, it2, case.spread),
    }
    transients = {
        name: responses(plant, control, case.initial_angles, case.duration) for name, control in controls.items()
    }
    sweep = {
        name: [r.stable for r in responses(plant, control, sweep_angles(case), case.duration)]
        for name, control in controls.items()
    }
    return PendulumReport(case, certificates, transients, sweep)


def _times(r: Response | None) -> str:
    if r is None:
        return "–"
    return "unstable" if not r.stable or r.rise is None else f"{r.rise:.2f} / {r.settling:.2f}"
