"""Compiled (numba) bookkeeping of one control tick, where NumPy's cost per call on (runs, J) arrays
would be most of the loop's own work: the health checks' fast path (:mod:`~mrrsim.sim.health`),
the encoders' readings (:mod:`~mrrsim.sim.sensors`), the rate observer's correction and the
loading of its model copies (:mod:`~mrrsim.sim.observer`), the actuator's saturation and motor
commands with the record's writes of the tick (:mod:`~mrrsim.sim.actuator`) and the record's
gather (:mod:`~mrrsim.sim.buffers`)."""

from __future__ import annotations

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def within(q, qd, q_limit: float, qd_limit: float) -> bool:
    """Whether every |q| ≤ q_limit and |q̇| ≤ q̇_limit (False where any is NaN): HealthCheck's fast path."""
    for i in range(q.shape[0]):
        for j in range(q.shape[1]):
            if not (abs(q[i, j]) <= q_limit and abs(qd[i, j]) <= qd_limit):
                return False
    return True


@_jit
def finite(commands) -> bool:
    """Whether every commanded torque is finite."""
    for v in commands.flat:
        if not np.isfinite(v):
            return False
    return True


@_jit
def measured(q, resolution, noisy, noise):
    """Row i of q (rad) as encoder i counts it, res_i·round(q/res_i) rounding half to even as
    np.round does (res_i 0: no counts), plus noise[i] where ``noisy[i]``: the encoders' readings."""
    out = np.empty(q.shape)
    for i in range(q.shape[0]):
        res = resolution[i]
        for j in range(q.shape[1]):
            v = q[i, j] if res == 0.0 else res * np.rint(q[i, j] / res)
            out[i, j] = v + noise[i, j] if noisy[i] else v
    return out


@_jit
def observed(q_meas, own, qpos, qvel, qadr, dadr, q_hat, qd_hat, a_hat, gains, hold, predicted, rate) -> None:
    """The rate observer's correction (:mod:`~mrrsim.sim.observer`) of its runs ``own`` from their
    measurements ``q_meas`` (rows, J), q̂̇ into ``rate``: the prediction (q⁻, q̇⁻) is the model's
    state after its period (joints ``qadr``/``dadr`` of row o of ``qpos``/``qvel`` for observed
    run o) plus the held â (``hold``: T²/2, T); then q̂ = q⁻ + L_q·r, q̂̇ = q̇⁻ + L_v·r and
    â = â + L_a·r with r = q_meas − q⁻. Before the first prediction the measurement is taken as q̂
    and the assumed q̂̇ returned."""
    for b in range(own.size):
        o = own[b]
        for j in range(q_meas.shape[1]):
            if predicted:
                q_hat[o, j] = qpos[o, qadr[j]] + a_hat[o, j] * hold[0]
                qd_hat[o, j] = qvel[o, dadr[j]] + a_hat[o, j] * hold[1]
                innovation = q_meas[b, j] - q_hat[o, j]
                q_hat[o, j] += gains[o, 0] * innovation
                qd_hat[o, j] += gains[o, 1] * innovation
                a_hat[o, j] += gains[o, 2] * innovation
            else:
                q_hat[o, j] = q_meas[b, j]
            rate[b, j] = qd_hat[o, j]


@_jit
def actuate(delayed, limit, gear, ctrl, act, tau) -> None:
    """τ = clip(delayed, −limit, limit) into ``tau`` and the motor commands τ/gear into ctrl[:, act]."""
    for i in range(delayed.shape[0]):
        for j in range(delayed.shape[1]):
            v = min(max(delayed[i, j], -limit[j]), limit[j])
            tau[i, j] = v
            ctrl[i, act[j]] = v / gear[j]


@_jit
def gather(row, source, src, dst) -> None:
    """row[dst] = source[src]: a controller's series copied from its workspace into the record."""
    for i in range(src.size):
        row[dst[i]] = source[src[i]]


@_jit
def settled(commands, delayed, limit, gear, ctrl, act, tau, q, qd, record_q, record_qd, record_cmd, record_tau) -> bool:
    """A tick's fast path after its commands (runs, J): False, touching nothing, if any is not finite;
    else the applied τ and motor commands (:func:`actuate`) and the record's true state (q, q̇),
    commanded and applied torques for the tick."""
    if not finite(commands):
        return False
    actuate(delayed, limit, gear, ctrl, act, tau)
    for i in range(q.shape[0]):
        for j in range(q.shape[1]):
            record_q[i, j], record_qd[i, j] = q[i, j], qd[i, j]
            record_cmd[i, j], record_tau[i, j] = commands[i, j], tau[i, j]
    return True


@_jit
def loaded(q_hat, qd_hat, rows, ctrl, qpos, qvel, qadr, dadr, ctrl_out) -> None:
    """The observer's models loaded for their step: the estimate (q̂, q̂̇) (runs, J) into the
    joints ``qadr``/``dadr`` of ``qpos``/``qvel``, and the motor commands of the loop's ``rows`` of
    ``ctrl`` into ``ctrl_out``."""
    for o in range(rows.size):
        for j in range(qadr.size):
            qpos[o, qadr[j]], qvel[o, dadr[j]] = q_hat[o, j], qd_hat[o, j]
        for u in range(ctrl.shape[1]):
            ctrl_out[o, u] = ctrl[rows[o], u]
