"""A PID controller type, added to mrrsim by a plugin: the worked example of docs/writing-a-controller.md.

mrrsim has a compiled PID of its own (``type: pid``, :mod:`mrrsim.control.pid`); this one is the
same idea written as a user writes a law, in NumPy, under a name of its own (``numpy_pid``), with
its integral clamped in deg·s rather than in N·m.

τ = Kp·e + Ki·∫e dt + Kd·ė per joint, with e = q_d − q (rad) and ė its rate (rad/s). Kp and Kd come
from the experiment's shared ``tuning`` block (Sec. 4.4.1's rule: every controller the same Kp and
Kd); Ki and the integral's clamp are this type's own keys. Load it with ``plugins: [pid_controller.py]``
in a config, or ``--plugin examples/plugins/pid_controller.py``.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from pydantic import Field

from mrrsim.control import ControlLaw, ControllerConfig, ControllerRow, PerJoint, per_joint, register_controller


class PIDController(ControllerConfig):
    """PID: the tuning block's Kp and Kd, and an integral term of its own, clamped against windup."""

    type: Literal["numpy_pid"]
    ki: PerJoint = Field(description="integral gain Ki, N·m/(rad·s); once for all joints or one per joint")
    integral_limit_deg_s: float = Field(
        5.0, gt=0, description="|∫e dt| is held within this per joint (anti-windup), deg·s"
    )

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PID", "type": "numpy_pid", "ki": 100.0}


class PID(ControlLaw):
    """The law of ``rows`` PID controllers at once: every gain an array of shape (rows, J)."""

    def __init__(self, kp: np.ndarray, ki: np.ndarray, kd: np.ndarray, integral_limit: np.ndarray) -> None:
        self.kp, self.ki, self.kd, self.integral_limit = kp, ki, kd, integral_limit
        self.integral = np.zeros_like(kp)

    def reset(self, batch: int, n_joints: int) -> None:
        """Called once per built law, before its first tick, with (its rows, J): the integral starts at 0.
        A law of one row runs any batch (its gains broadcast), as mrrsim's own laws do."""
        rows, joints = self.kp.shape
        if joints != n_joints or rows not in (1, batch):
            raise ValueError(f"a PID law of {self.kp.shape} gains cannot run {batch} rows of {n_joints} joints")
        self.integral = np.zeros((batch, n_joints))

    def __call__(self, e: np.ndarray, e_dot: np.ndarray, dt: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """τ (rows, J) in N·m from e (rad) and ė (rad/s), each (rows, J); ``dt`` the control period, s."""
        self.integral = np.clip(self.integral + e * dt, -self.integral_limit, self.integral_limit)
        u_pd = self.kp * e + self.kd * e_dot
        u_i = self.ki * self.integral
        return u_pd + u_i, {"u_pd": u_pd, "u_i": u_i}


def gains(rows: Sequence[ControllerRow], n_joints: int) -> tuple[np.ndarray, ...]:
    """Kp, Ki, Kd (from each row's tuning and entry) and the integral's clamp, each (rows, J)."""

    def each(value_of) -> np.ndarray:
        return np.array([value_of(config, tuning) for config, tuning in rows])

    kp = each(lambda c, t: per_joint(t.kp, n_joints, c.tuning_key("kp")))
    kd = each(lambda c, t: per_joint(t.kd, n_joints, c.tuning_key("kd")))
    ki = each(lambda c, t: per_joint(c.ki, n_joints, f"controllers[{c.name}].ki"))
    limit = each(lambda c, t: np.full(n_joints, np.radians(c.integral_limit_deg_s)))
    return kp, ki, kd, limit


def build(rows: Sequence[ControllerRow], n_joints: int) -> PID:
    """One law for all the rows that stack (every PID of a tracking group): row b is ``rows[b]``."""
    return PID(*gains(rows, n_joints))


register_controller("numpy_pid", PIDController, build, stack_key=lambda row: ())
