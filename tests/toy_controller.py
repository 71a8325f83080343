"""A controller type registered from outside mrrsim: one module, one registration line.

τ = K·e + D·ė with K = gain·Kp and D = gain·Kd from the tuning block, saturated at ±limit N·m.
"""

from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import Field

from mrrsim.control import ControlLaw, ControllerConfig, register_controller
from mrrsim.control.schema import per_joint


class ScaledPDController(ControllerConfig):
    """PD with its gains scaled and its torque saturated."""

    type: Literal["toy_scaled_pd"]
    gain: float = Field(1.0, gt=0, description="scale of Kp and Kd")
    limit: float = Field(50.0, gt=0, description="N·m")

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "toy", "type": "toy_scaled_pd", "gain": 0.5}


class ScaledPD(ControlLaw):
    def __init__(self, kp, kd, limit):
        self.kp, self.kd, self.limit = kp, kd, limit

    def __call__(self, e, e_dot, dt):
        u = np.clip(self.kp * e + self.kd * e_dot, -self.limit, self.limit)
        return u, {"u_toy": u}


def build(rows, n_joints):
    """Rows of one law: each controller's gains and limit (shape (rows, J) and (rows, 1))."""
    kp = np.array([c.gain * per_joint(t.kp, n_joints, c.tuning_key("kp")) for c, t in rows])
    kd = np.array([c.gain * per_joint(t.kd, n_joints, c.tuning_key("kd")) for c, t in rows])
    return ScaledPD(kp, kd, np.array([[c.limit] for c, _ in rows]))


register_controller("toy_scaled_pd", ScaledPDController, build, stack_key=lambda row: ())
