"""Computed torque (inverse dynamics): config entry, builder and registration (the law:
:mod:`mrrsim.control.baseline`; the model's terms from the loop: :mod:`mrrsim.control.model_terms`)."""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from pydantic import Field

from mrrsim.control.baseline import FrictionFeedforward, JointLaw, friction_args
from mrrsim.control.registry import ControllerRow, register_controller


class ComputedTorqueController(FrictionFeedforward):
    """τ = M(q̂)(q̈_d + Kd·ė + Kp·e) + c(q̂, q̂̇) + g(q̂) (+ friction), with Kp = ω², Kd = 2ζω: the error's
    own dynamics ë + Kd·ė + Kp·e = 0 on an exact model, set by a bandwidth and a damping ratio."""

    type: Literal["computed_torque"] = Field(description="the registered controller type")
    bandwidth_hz: float = Field(gt=0, description="f_n, the error dynamics' natural frequency (ω = 2π f_n), Hz")
    damping_ratio: float = Field(1.0, gt=0, description="ζ of the error dynamics")
    friction: bool = Field(True, description="also feed the model's friction forward")

    tuning_keys: ClassVar[frozenset[str]] = frozenset()
    example: ClassVar[dict[str, Any]] = {"name": "CT", "type": "computed_torque", "bandwidth_hz": 5.0}

    @property
    def model_terms(self) -> frozenset[str]:
        return frozenset({"mass", "bias", *(("friction",) if self.friction else ())})

    def gains(self) -> tuple[float, float]:
        """(Kp, Kd) in 1/s² and 1/s."""
        omega = 2 * math.pi * self.bandwidth_hz
        return omega**2, 2 * self.damping_ratio * omega


def build_computed_torque(rows: Sequence[ControllerRow], n_joints: int) -> JointLaw:
    """One computed-torque law whose row b is ``rows[b]``."""
    kp, kd = (np.repeat(np.array([c.gains() for c, _ in rows])[:, k, None], n_joints, axis=1) for k in (0, 1))
    return JointLaw("computed_torque", kp, kd, friction=rows[0].config.friction, **friction_args(rows, n_joints))


register_controller(
    "computed_torque",
    ComputedTorqueController,
    build_computed_torque,
    stack_key=lambda row: (row.config.friction, row.config.friction_velocity),
)
