"""V_m(q, a)b, the Coriolis/centripetal matrix of (4.1) times a vector, from MuJoCo's own dynamics.

MuJoCo's ``qfrc_bias`` is C(q, q̇) + G(q) (recursive Newton-Euler at zero acceleration). With
gravity off it is c(q, v) = V_m(q, v)v, a quadratic form in v, so its polarisation

    V_m(q, a)b = ½[c(q, a + b) − c(q, a) − c(q, b)]

is the symmetric bilinear form Σᵢⱼ cᵢⱼₖ(q) aᵢbⱼ of the Christoffel symbols: V_m in the form for
which Ṁ − 2V_m is skew (the property (4.38)–(4.39) use). f₂ = V_m(q, q̇)(q̇_d + Λe) (4.32), the
term u_e approximates, is ``coriolis(model, q, q̇, q̇_d + Λe)``.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from mrrsim.robot.readout import RobotReadout

FloatArray = NDArray[np.float64]


def coriolis(model: mujoco.MjModel, q: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """V_m(q, a)b in N·m, shape (N, J), for N samples of joint angles q (rad) and vectors a, b
    (rad/s), each (N, J) or (J,)."""
    robot = RobotReadout.from_model(model)
    qadr, dadr = np.array(robot.qpos_adr), np.array(robot.dof_adr)
    q, a, b = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, a, b))
    q, a, b = np.broadcast_arrays(q, a, b)
    if q.shape[-1] != robot.n_joints:
        raise ValueError(f"the robot has {robot.n_joints} joints; got samples of {q.shape[-1]}")
    gravity = model.opt.gravity.copy()
    data = mujoco.MjData(model)
    out = np.empty(q.shape)
    try:
        model.opt.gravity[:] = 0.0
        for n in range(q.shape[0]):
            data.qpos[qadr], data.qvel[:] = q[n], 0.0
            mujoco.mj_fwdPosition(model, data)
            bias = []
            for v in (a[n] + b[n], a[n], b[n]):
                data.qvel[dadr] = v
                mujoco.mj_fwdVelocity(model, data)
                bias.append(data.qfrc_bias[dadr].copy())
            out[n] = 0.5 * (bias[0] - bias[1] - bias[2])
    finally:
        model.opt.gravity[:] = gravity
    return out
