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


@dataclasses.dataclass(frozen=True)
class PlantBounds:
    """The plant's bounds that (4.47)–(4.48) use: M_B = max ‖M(q)‖ (kg·m²), F_B the viscous
    friction bound (N·m·s/rad), K_B the Coulomb friction bound (N·m) and G_B = max ‖G(q)‖ (N·m)."""

    M_B: float
    F_B: float
    K_B: float
    G_B: float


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
    bounds: PlantBounds,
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
