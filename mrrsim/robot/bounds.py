"""Bounds on a robot's dynamics over its configuration space, for Chapter 4's UUB condition.

M(q)q̈ + V_m(q, q̇)q̇ + F(q̇) + G(q) = τ (4.1) with the properties (4.11):
‖M(q)‖ ≤ M_B, ‖V_m(q, q̇)q̇‖ ≤ V_B‖q̇‖², ‖F(q̇)‖ ≤ F_B‖q̇‖ + K_B and ‖G(q)‖ ≤ G_B (2-norms).
M, V_m q̇ and G come from MuJoCo (``mj_fullM``, ``qfrc_bias``) on a grid over every joint's full
turn; F is the model's viscous damping (F_B = max coefficient) and Coulomb friction loss
(K_B = its norm), joint side.
"""

from __future__ import annotations

import dataclasses
import itertools

import mujoco
import numpy as np

from mrrsim.robot.readout import RobotReadout


@dataclasses.dataclass(frozen=True)
class DynamicsBounds:
    M_B: float
    """max ‖M(q)‖, kg·m²."""
    V_B: float
    """max ‖V_m(q, q̇)q̇‖ / ‖q̇‖², kg·m² (q̇ over unit directions)."""
    F_B: float
    """viscous friction bound, N·m·s/rad."""
    K_B: float
    """Coulomb friction bound, N·m."""
    G_B: float
    """max ‖G(q)‖, N·m."""


def dynamics_bounds(model: mujoco.MjModel, points: int = 25, directions: int = 16) -> DynamicsBounds:
    """The bounds of (4.11) over a ``points``-per-joint grid of q ∈ [−π, π) and ``directions``
    unit rates per configuration."""
    robot = RobotReadout.from_model(model)
    qadr = np.array(robot.qpos_adr)
    dadr = np.array(robot.dof_adr)
    data = mujoco.MjData(model)
    full = np.zeros((model.nv, model.nv))
    rng = np.random.default_rng(0)
    rates = rng.normal(size=(directions, len(dadr)))
    rates /= np.linalg.norm(rates, axis=1, keepdims=True)
    m_b = v_b = g_b = 0.0
    for q in itertools.product(np.linspace(-np.pi, np.pi, points, endpoint=False), repeat=len(qadr)):
        data.qpos[qadr], data.qvel[:] = q, 0.0
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, full)
        m_b = max(m_b, float(np.linalg.norm(full[np.ix_(dadr, dadr)], 2)))
        gravity = data.qfrc_bias[dadr].copy()
        g_b = max(g_b, float(np.linalg.norm(gravity)))
        for rate in rates:
            data.qvel[dadr] = rate
            mujoco.mj_forward(model, data)
            v_b = max(v_b, float(np.linalg.norm(data.qfrc_bias[dadr] - gravity)))
        data.qvel[:] = 0.0
    return DynamicsBounds(
        M_B=m_b,
        V_B=v_b,
        F_B=float(model.dof_damping[dadr].max()),
        K_B=float(np.linalg.norm(model.dof_frictionloss[dadr])),
        G_B=g_b,
    )
