"""The PD controller, the thesis's baseline (Sec. 4.4.1): law, config entry and registration."""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.control.laws import ControlLaw, FloatArray, Parts
from mrrsim.control.registry import ControllerRow, register_controller
from mrrsim.control.schema import ControllerConfig, per_joint


class PD(ControlLaw):
    """u_PD = Kp·e + Kd·ė per joint (4.23); Kp in N·m/rad, Kd in N·m·s/rad, each of shape (), (J,)
    or (rows, J)."""

    def __init__(self, kp: ArrayLike, kd: ArrayLike) -> None:
        self.kp = np.asarray(kp, dtype=float)
        self.kd = np.asarray(kd, dtype=float)

    def torque(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        return self.kp * e + self.kd * e_dot

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        u = self.torque(e, e_dot)
        return u, {"u_pd": u}


class PDController(ControllerConfig):
    """PD alone, with the tuning block's Kp and Kd."""

    type: Literal["pd"]

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PD", "type": "pd"}


def build_pd(rows: Sequence[ControllerRow], n_joints: int) -> PD:
    """One PD law whose row b has rows[b]'s Kp and Kd."""
    gains = [[per_joint(getattr(t, key), n_joints, cfg.tuning_key(key)) for key in ("kp", "kd")] for cfg, t in rows]
    return PD(*np.array(gains).transpose(1, 0, 2))


register_controller("pd", PDController, build_pd, stack_key=lambda row: ())
