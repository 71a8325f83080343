"""Sliding mode with a boundary layer, model-free or through the robot's model: config entry, builder
and registration (the law: :mod:`mrrsim.control.baseline`)."""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from pydantic import Field

from mrrsim.control.baseline import FrictionFeedforward, JointLaw, friction_args, pd_gains
from mrrsim.control.registry import ControllerRow, register_controller


class SlidingModeController(FrictionFeedforward):
    """s = ė + λe: model-free, τ = Kp·e + Kd·ė + K·sat(s/φ) (K in N·m); with ``uses_model``,
    τ = M(q̂)(q̈_d + λė + K·sat(s/φ)) + c + g (+ friction) + Kp·e + Kd·ė (K in rad/s²)."""

    type: Literal["sliding_mode"] = Field(description="the registered controller type")
    slope: float = Field(gt=0, description="λ of s = ė + λe, 1/s")
    switching_gain: float = Field(ge=0, description="K: N·m model-free, rad/s² through the model")
    boundary_layer_deg_s: float = Field(gt=0, description="φ, the boundary layer's half-width on s, deg/s")
    uses_model: bool = Field(False, description="act through the controller's model (M, c + g)")
    friction: bool = Field(False, description="with uses_model, also feed the model's friction forward")

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {
        "name": "SMC", "type": "sliding_mode", "slope": 10.0, "switching_gain": 20.0, "boundary_layer_deg_s": 5.0,
    }  # fmt: skip

    @property
    def model_terms(self) -> frozenset[str]:
        if not self.uses_model:
            return frozenset()
        return frozenset({"mass", "bias", *(("friction",) if self.friction else ())})


def build_sliding_mode(rows: Sequence[ControllerRow], n_joints: int) -> JointLaw:
    """One sliding-mode law whose row b is ``rows[b]`` (rows that stack share ``uses_model`` and friction)."""
    first = rows[0].config
    if first.friction and not first.uses_model:
        raise ValueError(f"controllers[{first.name}].friction: the friction feedforward needs uses_model: true")

    def per(value_of) -> np.ndarray:
        return np.array([[value_of(c)] * n_joints for c, _ in rows], dtype=float)

    return JointLaw(
        "sliding_mode", *pd_gains(rows, n_joints), slope=per(lambda c: c.slope),
        switching=per(lambda c: c.switching_gain), layer=per(lambda c: math.radians(c.boundary_layer_deg_s)),
        inertial=first.uses_model, friction=first.friction, **friction_args(rows, n_joints),
    )  # fmt: skip


register_controller(
    "sliding_mode",
    SlidingModeController,
    build_sliding_mode,
    stack_key=lambda row: (row.config.uses_model, row.config.friction, row.config.friction_velocity),
)
