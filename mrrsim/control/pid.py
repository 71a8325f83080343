"""PID with anti-windup, built in: config entry, builder and registration (the law: :mod:`mrrsim.control.baseline`)."""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from pydantic import Field

from mrrsim.control.baseline import JointLaw, gains, pd_gains
from mrrsim.control.registry import ControllerRow, register_controller
from mrrsim.control.schema import ControllerConfig, PerJoint


class PIDController(ControllerConfig):
    """PID: the tuning block's Kp and Kd, and an integral term of its own held within a bound (anti-windup)."""

    type: Literal["pid"] = Field(description="the registered controller type")
    ki: PerJoint = Field(description="integral gain Ki, N·m/(rad·s); once for all joints or one per joint")
    integral_limit: PerJoint = Field(
        description="the integral term's bound |Ki·∫e dt|, N·m: the integral stops growing there (anti-windup)"
    )

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PID", "type": "pid", "ki": 2000.0, "integral_limit": 20.0}


def build_pid(rows: Sequence[ControllerRow], n_joints: int) -> JointLaw:
    """One PID law whose row b is ``rows[b]``."""
    ki, limit = gains(rows, n_joints, "ki"), gains(rows, n_joints, "integral_limit")
    if np.any(ki <= 0) or np.any(limit < 0):
        raise ValueError(f"controllers[{rows[0].config.name}]: a PID needs ki > 0 and integral_limit >= 0")
    return JointLaw("pid", *pd_gains(rows, n_joints), ki=ki, integral_limit=limit)


register_controller("pid", PIDController, build_pid, stack_key=lambda row: ())
