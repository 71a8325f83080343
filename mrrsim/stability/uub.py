"""Chapter 4's ultimate-boundedness condition for the PD + fuzzy tracking controller.

−rᵀK_PD r + rᵀφ ≤ (A‖r‖ + B)‖r‖ (4.46), with
A = −K_PD,min + M_B·max eig(Λ) + F_B (4.47) and
B = M_B‖q̈_d‖ + F_B‖q̇_d‖ + K_B + G_B + D_B + ε_N (4.48):
if A < 0, V̇ < 0 for every ‖r‖ > R = −B/A, so the filtered error r = ė + Λe is ultimately
bounded by R, and e by R / min eig(Λ).

Reading for mrrsim's PD (u_PD = Kp·e + Kd·ė, EQUATIONS.md on (4.23)): Kp·e + Kd·ė = Kd(ė +
(Kp/Kd)e), so K_PD = diag(Kd) and Λ = diag(Kp/Kd) in SI units. ‖q̇_d‖ and ‖q̈_d‖ are the
reference's largest rate and acceleration over all joints; D_B bounds the configured
disturbances; ε_N, the approximation error of the fuzzy term, is an input (the thesis gives no
value).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mrrsim.robot.bounds import DynamicsBounds


@dataclasses.dataclass(frozen=True)
class UubResult:
    A: float
    B: float
    K_PD_min: float
    lambda_max: float
    lambda_min: float
    qd_max: float
    qdd_max: float

    @property
    def bounded(self) -> bool:
        """A < 0: the condition holds and r is ultimately bounded."""
        return self.A < 0

    @property
    def R(self) -> float | None:
        """−B/A, rad/s: the ultimate bound on ‖r‖ (None when A ≥ 0)."""
        return -self.B / self.A if self.A < 0 else None

    @property
    def error_bound(self) -> float | None:
        """R / min eig(Λ), rad: the ultimate bound on ‖e‖."""
        return None if self.R is None else self.R / self.lambda_min


def uub(
    bounds: DynamicsBounds,
    kp: np.ndarray,
    kd: np.ndarray,
    qd_max: float,
    qdd_max: float,
    disturbance: float = 0.0,
    epsilon: float = 0.0,
) -> UubResult:
    """A (4.47), B (4.48) for PD gains kp (N·m/rad) and kd (N·m·s/rad) per joint."""
    kp, kd = np.atleast_1d(np.asarray(kp, dtype=float)), np.atleast_1d(np.asarray(kd, dtype=float))
    if (kd <= 0).any() or (kp <= 0).any():
        raise ValueError("Kp and Kd must be positive on every joint for the UUB condition")
    lam = kp / kd
    A = -float(kd.min()) + bounds.M_B * float(lam.max()) + bounds.F_B
    B = bounds.M_B * qdd_max + bounds.F_B * qd_max + bounds.K_B + bounds.G_B + disturbance + epsilon
    return UubResult(A, B, float(kd.min()), float(lam.max()), float(lam.min()), qd_max, qdd_max)


def experiment_uub(config, epsilon: float = 0.0) -> list[tuple[str, DynamicsBounds, UubResult]]:
    """(robot label, bounds, result) for every robot of an experiment config, with its shared PD
    tuning, its reference (rates and accelerations sampled at the control period over the run)
    and its disturbances (D_B: per joint the sum of |magnitude|, 3σ for noise)."""
    from mrrsim.experiment.build import per_joint, reference, robot_description
    from mrrsim.experiment.suite import robot_labels
    from mrrsim.robot import RobotReadout, build
    from mrrsim.robot.bounds import dynamics_bounds

    out = []
    for label, item in zip(robot_labels(config), config.robots):
        model = build(robot_description(item))[0]
        n_joints = RobotReadout.from_model(model).n_joints
        ref = reference(config.reference, n_joints)
        dt = config.sim.control_period
        t = np.arange(0.0, config.sim.duration + dt, dt)
        rates = np.array([ref(x)[1] for x in t])
        accelerations = np.gradient(rates, dt, axis=0)
        torque = np.zeros(n_joints)
        for d in config.disturbances:
            if d.joint <= n_joints:
                torque[d.joint - 1] += abs(d.magnitude) * (3.0 if d.kind == "noise" else 1.0)
        bounds = dynamics_bounds(model)
        result = uub(
            bounds,
            per_joint(config.tuning.kp, n_joints, "tuning.kp"),
            per_joint(config.tuning.kd, n_joints, "tuning.kd"),
            float(np.linalg.norm(rates, axis=1).max()),
            float(np.linalg.norm(accelerations, axis=1).max()),
            float(np.linalg.norm(torque)),
            epsilon,
        )
        out.append((label, bounds, result))
    return out


def uub_text(rows, epsilon: float) -> str:
    lines = [
        "## Chapter 4's UUB condition, (4.46)–(4.49)",
        "",
        f"K_PD = diag(Kd), Λ = diag(Kp/Kd); ε_N = {epsilon:g} N·m. Bounds over every joint's full turn.",
        "",
        "| robot | M_B (kg·m²) | V_B (kg·m²) | F_B (N·m·s/rad) | K_B (N·m) | G_B (N·m) | ‖q̇_d‖ max (rad/s) | ‖q̈_d‖ max (rad/s²) | A (4.47) | B (4.48) | A < 0 | R = −B/A (rad/s) | ‖e‖ bound (deg) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, b, r in rows:
        radius = "–" if r.R is None else f"{r.R:.4g}"
        error = "–" if r.error_bound is None else f"{np.degrees(r.error_bound):.4g}"
        lines.append(
            f"| {label} | {b.M_B:.4g} | {b.V_B:.4g} | {b.F_B:.4g} | {b.K_B:.4g} | {b.G_B:.4g} | {r.qd_max:.4g} | "
            f"{r.qdd_max:.4g} | {r.A:.4g} | {r.B:.4g} | {'yes' if r.bounded else 'no'} | {radius} | {error} |"
        )
    for label, b, r in rows:
        if not r.bounded:
            lam = (r.K_PD_min - b.F_B) / b.M_B
            lines.append(
                f"- {label}: A ≥ 0, so (4.49) certifies nothing for this tuning. At this Kd it would hold with "
                f"Λ = Kp/Kd < (Kd_min − F_B)/M_B = {lam:.4g} 1/s, i.e. Kp < {lam * r.K_PD_min:.4g} N·m/rad. The "
                "condition is sufficient only: the simulated loop tracks regardless (mrrsim run)."
            )
    return "\n".join(lines)
