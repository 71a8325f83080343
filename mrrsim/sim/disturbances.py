"""Disturbance torques τ_d (4.8) on the joints, and scheduled changes of the payload mass."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class Disturbance:
    """τ_d on one joint (index ``joint``), N·m joint side, held over each control period.

    ``kind``: ``step`` (``magnitude`` from ``start`` s on), ``sine`` (``magnitude``·sin(2π
    ``frequency`` t), from ``start``) or ``noise`` (Gaussian, standard deviation
    ``magnitude``, drawn from the run's seeded generator each tick, from ``start``).
    """

    kind: str
    joint: int
    magnitude: float
    start: float = 0.0
    frequency: float = 0.0

    def __call__(self, t: float, rng: np.random.Generator) -> float:
        if t < self.start:
            return 0.0
        if self.kind == "step":
            return self.magnitude
        if self.kind == "sine":
            return self.magnitude * np.sin(2 * np.pi * self.frequency * t)
        if self.kind == "noise":
            return float(rng.normal(0.0, self.magnitude))
        raise ValueError(f"unknown disturbance kind {self.kind!r}")


@dataclasses.dataclass(frozen=True)
class PayloadChange:
    """At time ``time`` s the payload becomes ``mass`` kg (its shape, and so its inertia per kg, kept)."""

    time: float
    mass: float


def disturbance_torque(
    disturbances: tuple[Disturbance, ...], n_joints: int, t: float, rng: np.random.Generator
) -> FloatArray:
    """Σ τ_d of every disturbance at time t, shape (J,)."""
    tau = np.zeros(n_joints)
    for d in disturbances:
        tau[d.joint] += d(t, rng)
    return tau
