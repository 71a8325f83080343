"""Chapter 4's UUB condition for an experiment config: each robot's dynamics bounds, its PD
tuning, reference and disturbances through :func:`mrrsim.stability.uub.uub` (4.46)–(4.49), with
ε_N of (4.34) measured along a simulated run (:mod:`mrrsim.experiment.coriolis_fit`) or given."""

from __future__ import annotations

import dataclasses

import numpy as np

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.control.schema import per_joint
from mrrsim.control import Reference as ReferenceTrajectory
from mrrsim.experiment.build import reference, robot_description
from mrrsim.experiment.coriolis_fit import CoriolisFit, fit_compensator
from mrrsim.experiment.suite import robot_labels
from mrrsim.robot import RobotReadout, build
from mrrsim.robot.bounds import DynamicsBounds, dynamics_bounds
from mrrsim.stability.uub import PlantBounds, UubResult, uub


@dataclasses.dataclass(frozen=True)
class UubRow:
    """One robot's condition: its bounds, and (case, ε_N in N·m, result) per value of ε_N."""

    robot: str
    bounds: DynamicsBounds
    cases: list[tuple[str, float, UubResult]]
    fit: CoriolisFit | None


def experiment_uub(config: ExperimentConfig, epsilon: float | None = None) -> list[UubRow]:
    """Every robot of an experiment config, with its shared PD tuning, its reference (rates and
    accelerations sampled at the control period over the run) and its disturbances (D_B: per joint
    the sum of |magnitude|, 3σ for noise). ``epsilon`` None: two cases, ε_N without u_e (max ‖f₂‖
    along the baseline's run) and with the compensator's basis fitted to f₂ by least squares; a
    number: that ε_N alone."""
    fits = {f.robot: f for f in fit_compensator(config)} if epsilon is None else {}
    out = []
    for label, item in zip(robot_labels(config), config.robots):
        model = build(robot_description(item))[0]
        n_joints = RobotReadout.from_model(model).n_joints
        ref = reference(config.reference, n_joints)
        rate_peak, acceleration_peak = reference_peaks(ref, config.sim.duration, config.sim.control_period)
        torque = np.zeros(n_joints)
        for d in config.disturbances:
            if d.joint <= n_joints:
                torque[d.joint - 1] += abs(d.magnitude) * (3.0 if d.kind == "noise" else 1.0)
        bounds = dynamics_bounds(model)
        fit = fits.get(label)
        cases = (
            [("given", epsilon)]
            if fit is None
            else [("without u_e", fit.f2_max), (f"with u_e ({fit.centres} centres, LS)", fit.epsilon_n)]
        )
        kp, kd = (per_joint(getattr(config.tuning, k), n_joints, f"tuning.{k}") for k in ("kp", "kd"))
        results = [
            (
                case,
                eps,
                uub(
                    PlantBounds(bounds.M_B, bounds.F_B, bounds.K_B, bounds.G_B),
                    kp,
                    kd,
                    rate_peak,
                    acceleration_peak,
                    float(np.linalg.norm(torque)),
                    eps,
                ),
            )
            for case, eps in cases
        ]
        out.append(UubRow(label, bounds, results, fit))
    return out


def reference_peaks(ref: ReferenceTrajectory, duration: float, dt: float, chunk: int = 65536) -> tuple[float, float]:
    """max ‖q̇_d‖ and max ‖q̈_d‖ over the samples 0, dt, … of [0, duration + dt), q̈_d by
    ``np.gradient`` (central differences, one-sided at the ends), evaluated ``chunk`` samples at a
    time so that memory does not grow with the duration."""
    n = int(np.ceil((duration + dt) / dt - 1e-9))
    rate_peak = acceleration_peak = 0.0
    for start in range(0, n, chunk):
        lo, hi = max(start - 1, 0), min(start + chunk + 1, n)  # one sample of overlap each side
        rates = ref(np.arange(lo, hi) * dt)[1]
        mine = slice(start - lo, start - lo + min(chunk, n - start))
        accelerations = np.gradient(rates, dt, axis=0)[mine]
        rate_peak = max(rate_peak, float(np.linalg.norm(rates[mine], axis=1).max()))
        acceleration_peak = max(acceleration_peak, float(np.linalg.norm(accelerations, axis=1).max()))
    return rate_peak, acceleration_peak


def uub_text(rows: list[UubRow]) -> str:
    lines = [
        "## Chapter 4's UUB condition, (4.46)–(4.49)",
        "",
        "K_PD = diag(Kd), Λ = diag(Kp/Kd). Bounds over every joint's full turn. ε_N bounds ‖V_m(q̇_d + Λe) − u_e‖ "
        "(4.34): without u_e, the largest ‖V_m(q, q̇)(q̇_d + Λe)‖ along the baseline's simulated run; with u_e, the "
        "largest residual of the compensator's RBF basis fitted to it by least squares (the ideal weights; online "
        "weights approach them only under persistent excitation).",
        "",
        "| robot | ε_N case | M_B (kg·m²) | V_B (kg·m²) | F_B (N·m·s/rad) | K_B (N·m) | G_B (N·m) | ‖q̇_d‖ max (rad/s) | "
        "‖q̈_d‖ max (rad/s²) | ε_N (N·m) | A (4.47) | B (4.48) | A < 0 | R = −B/A (rad/s) | ‖e‖ bound (deg) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        b = row.bounds
        for case, eps, r in row.cases:
            radius = "–" if r.R is None else f"{r.R:.4g}"
            error = "–" if r.error_bound is None else f"{np.degrees(r.error_bound):.4g}"
            lines.append(
                f"| {row.robot} | {case} | {b.M_B:.4g} | {b.V_B:.4g} | {b.F_B:.4g} | {b.K_B:.4g} | {b.G_B:.4g} | "
                f"{r.qd_max:.4g} | {r.qdd_max:.4g} | {eps:.4g} | {r.A:.4g} | {r.B:.4g} | {'yes' if r.bounded else 'no'} | "
                f"{radius} | {error} |"
            )
    for row in rows:
        if row.fit is not None:
            f = row.fit
            lines.append(
                f"- {row.robot}: ε_N fitted over {f.samples} samples of the baseline's run, "
                f"{100 * f.relative:.3g} % of max ‖f₂‖ = {f.f2_max:.4g} N·m."
            )
    for row in rows:
        _, _, r = row.cases[0]
        if not r.bounded:
            lam = (r.K_PD_min - row.bounds.F_B) / row.bounds.M_B
            lines.append(
                f"- {row.robot}: A ≥ 0, so (4.49) certifies nothing for this tuning. At this Kd it would hold with "
                f"Λ = Kp/Kd < (Kd_min − F_B)/M_B = {lam:.4g} 1/s, i.e. Kp < {lam * r.K_PD_min:.4g} N·m/rad. The "
                "condition is sufficient only: the simulated loop tracks regardless (mrrsim run)."
            )
    return "\n".join(lines)
