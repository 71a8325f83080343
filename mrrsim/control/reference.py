"""Reference trajectories q_d(t) with their rates q̇_d(t), in radians, one column per joint.

Each is a pure function of time: ``reference(t)`` returns ``(q_d, q̇_d)`` of shape (J,) for a
scalar t (or (..., J) for an array of times), and ``reference.acceleration(t)`` q̈_d.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


class Reference:
    """A joint-space reference q_d(t)."""

    n_joints: int

    def __call__(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        raise NotImplementedError

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """q̈_d(t), rad/s², (J,) for a scalar t (or (..., J)): what computed torque and a model-based
        sliding mode feed forward. A reference of one's own that those laws run implements it.

        Parameters
        ----------
        t
            The time, s.
        """
        raise NotImplementedError(f"the reference {type(self).__name__} gives no acceleration q̈_d")


@dataclasses.dataclass(frozen=True)
class MultiSine(Reference):
    """q_d = offset + Σₖ Aₖ sin(2π fₖ t + φₖ) per joint; amplitude and offset in rad, f in Hz.

    ``amplitude``, ``frequency`` and ``phase`` have shape (K, J): K components for J joints.
    One component with A = π/2 and f = 0.05 Hz is the thesis's q_d = A sin(2πft), (4.51).

    Parameters
    ----------
    amplitude
        Aₖ per component and joint, rad, (K, J).
    frequency
        fₖ, Hz, (K, J).
    phase
        φₖ, rad, (K, J).
    offset
        The offset per joint, rad, (J,).
    """

    amplitude: FloatArray
    frequency: FloatArray
    phase: FloatArray
    offset: FloatArray

    def __post_init__(self) -> None:
        for name in ("amplitude", "frequency", "phase"):
            object.__setattr__(self, name, np.atleast_2d(np.asarray(getattr(self, name), dtype=float)))
        shape = np.broadcast_shapes(self.amplitude.shape, self.frequency.shape, self.phase.shape)
        for name in ("amplitude", "frequency", "phase"):
            object.__setattr__(self, name, np.broadcast_to(getattr(self, name), shape).copy())
        object.__setattr__(self, "offset", np.broadcast_to(np.asarray(self.offset, dtype=float), shape[1:]).copy())
        object.__setattr__(self, "n_joints", shape[1])
        object.__setattr__(self, "omega", 2 * np.pi * self.frequency)
        object.__setattr__(self, "rate_amplitude", self.amplitude * self.omega)

    def __call__(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        arg = self.omega * np.asarray(t, dtype=float)[..., None, None] + self.phase
        return self.offset + np.add.reduce(self.amplitude * np.sin(arg), axis=-2), np.add.reduce(
            self.rate_amplitude * np.cos(arg), axis=-2
        )

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """q̈_d = −Σₖ Aₖωₖ² sin(ωₖt + φₖ), rad/s².

        Parameters
        ----------
        t
            The time, s.
        """
        arg = self.omega * np.asarray(t, dtype=float)[..., None, None] + self.phase
        return -np.add.reduce(self.rate_amplitude * self.omega * np.sin(arg), axis=-2)


def sine(amplitude: ArrayLike, frequency: ArrayLike, n_joints: int) -> MultiSine:
    """The thesis's reference (4.51): q_d = A sin(2πft) on every joint (A in rad, f in Hz).

    Parameters
    ----------
    amplitude
        A, rad.
    frequency
        f, Hz.
    n_joints
        J.
    """
    return MultiSine(np.full((1, n_joints), amplitude), np.full((1, n_joints), frequency), np.zeros((1, n_joints)), 0.0)


@dataclasses.dataclass(frozen=True)
class PointToPoint(Reference):
    """A minimum-jerk move from ``start`` to ``goal`` (rad, per joint) over ``duration`` s,
    beginning at ``t0``: q_d = start + (goal − start)·(10s³ − 15s⁴ + 6s⁵), s = (t − t0)/duration
    clipped to [0, 1]. Position, rate and acceleration are continuous.

    Parameters
    ----------
    start
        The start angle per joint, rad.
    goal
        The goal angle per joint, rad.
    duration
        The move's duration, s.
    t0
        When the move begins, s.
    """

    start: FloatArray
    goal: FloatArray
    duration: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        start, goal = np.broadcast_arrays(np.asarray(self.start, dtype=float), np.asarray(self.goal, dtype=float))
        if start.ndim != 1 or not self.duration > 0:
            raise ValueError("PointToPoint needs per-joint start and goal vectors and a positive duration")
        object.__setattr__(self, "start", start.copy())
        object.__setattr__(self, "goal", goal.copy())
        object.__setattr__(self, "n_joints", start.shape[0])

    def __call__(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        s = np.clip((np.asarray(t, dtype=float) - self.t0) / self.duration, 0.0, 1.0)[..., None]
        inside = (s > 0) & (s < 1)
        shape = s**3 * (10 - 15 * s + 6 * s**2)
        rate = np.where(inside, 30 * s**2 * (1 - s) ** 2 / self.duration, 0.0)
        delta = self.goal - self.start
        return self.start + delta * shape, delta * rate

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """q̈_d = (goal − start)·60s(1 − s)(1 − 2s)/duration² inside the move, 0 outside, rad/s².

        Parameters
        ----------
        t
            The time, s.
        """
        s = np.clip((np.asarray(t, dtype=float) - self.t0) / self.duration, 0.0, 1.0)[..., None]
        inside = (s > 0) & (s < 1)
        return (self.goal - self.start) * np.where(inside, 60 * s * (1 - s) * (1 - 2 * s) / self.duration**2, 0.0)
