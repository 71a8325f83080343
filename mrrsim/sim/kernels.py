"""Compiled (numba) bookkeeping of one control tick, where NumPy's cost per call on (runs, J) arrays
would be most of the loop's own work: the health checks' fast path (:mod:`~mrrsim.sim.health`),
the encoder's quantization (:mod:`~mrrsim.sim.sensors`), the actuator's saturation and motor
commands (:mod:`~mrrsim.sim.actuator`) and the record's gather (:mod:`~mrrsim.sim.buffers`)."""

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
def quantised(q, resolution: float):
    """res·round(q/res), rounding half to even as np.round does: the encoder's counts, in rad."""
    out = np.empty(q.shape)
    for i in range(q.shape[0]):
        for j in range(q.shape[1]):
            out[i, j] = resolution * np.rint(q[i, j] / resolution)
    return out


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
