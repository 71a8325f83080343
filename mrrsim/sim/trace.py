"""A run's record: columnar numpy arrays, one row per control tick."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclasses.dataclass
class Trace:
    """Everything sampled at the control ticks t_k = k·T, in SI units (rad, rad/s, N·m).

    ``q``, ``qd`` are the true joint state; ``q_meas`` what the encoder gave; ``q_d``, ``qd_d``
    the reference; ``e = q_d − q`` and ``e_dot = q̇_d − q̇`` the true errors; ``tau_cmd`` the
    controller's output, ``tau`` the torque applied after delay and saturation, ``tau_d`` the
    disturbance. ``controller`` holds the controller's components and internals
    (``u_pd``, ``u_fuzzy``, ``e``, ``e_dot``, ``qd_est`` as it measured them, ``f_lower``,
    ``theta``, …), each with the tick as first axis.
    ``failure`` is None, or why and when the run stopped early.
    """

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    q_meas: FloatArray
    q_d: FloatArray
    qd_d: FloatArray
    tau_cmd: FloatArray
    tau: FloatArray
    tau_d: FloatArray
    controller: dict[str, FloatArray]
    failure: str | None = None

    @property
    def e(self) -> FloatArray:
        return self.q_d - self.q

    @property
    def e_dot(self) -> FloatArray:
        return self.qd_d - self.qd

    def __len__(self) -> int:
        return len(self.t)
