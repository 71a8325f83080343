"""A run's record: columnar numpy arrays, one row per control tick."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclasses.dataclass
class Trace:
    """Everything sampled at the control ticks t_k = k·T, in SI units (rad, rad/s, N·m).

    Per-joint series have shape (T, J); :attr:`e` = q_d − q and :attr:`e_dot` = q̇_d − q̇ are the
    true errors.

    Parameters
    ----------
    t
        The tick times, s, (T,).
    q, qd
        The true joint angles (rad) and rates (rad/s).
    q_meas
        What the encoder gave, rad.
    q_d, qd_d
        The reference and its rate.
    tau_cmd
        The controller's output, N·m.
    tau
        The torque applied after delay and saturation, N·m.
    tau_d
        The disturbance torque, N·m.
    controller
        The controller's components and internals (``u_pd``, ``u_fuzzy``, ``e``, ``e_dot``,
        ``qd_est`` as it measured them, ``f_lower``, ``theta``, …), each with the tick as first axis.
    failure
        None, or why and when the run stopped early.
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
        """The true error e = q_d − q, rad."""
        return self.q_d - self.q

    @property
    def e_dot(self) -> FloatArray:
        """The true rate error ė = q̇_d − q̇, rad/s."""
        return self.qd_d - self.qd

    def __len__(self) -> int:
        return len(self.t)
