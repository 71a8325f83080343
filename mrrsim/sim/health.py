"""Health checks: which runs must stop, and why, in words that name the joint."""

from __future__ import annotations

import math

import numpy as np

from mrrsim.config.experiment import SimConfig
from mrrsim.robot import RobotReadout
from mrrsim.sim.kernels import finite, within


def joint_name(robot: RobotReadout, index: int) -> str:
    return f"joint {index + 1} ({robot.joints[index].module})"


class HealthCheck:
    """A run stops when its state turns non-finite or leaves the configured limits, or when its
    controller commands a non-finite torque (MuJoCo would zero a NaN control silently)."""

    def __init__(self, settings: SimConfig, robot: RobotReadout) -> None:
        self.q_limit, self.qd_limit, self.robot = settings.q_limit, settings.qd_limit, robot

    def unhealthy(self, q: np.ndarray, qd: np.ndarray, active: np.ndarray) -> np.ndarray | None:
        """Active runs whose state must stop them; None when every run is healthy (the fast path)."""
        if self.q_limit is not None and self.qd_limit is not None and within(q, qd, self.q_limit, self.qd_limit):
            return None
        q_ok = np.abs(q) <= self.q_limit if self.q_limit is not None else np.isfinite(q)
        qd_ok = np.abs(qd) <= self.qd_limit if self.qd_limit is not None else np.isfinite(qd)
        healthy = (q_ok & qd_ok).all(axis=1)  # NaN fails every comparison
        return None if healthy.all() else active & ~healthy

    def state_reason(self, q: np.ndarray, qd: np.ndarray) -> str:
        """Why a run whose state is not healthy must stop: the first offending joint."""
        for j in range(len(q)):
            if not (np.isfinite(q[j]) and np.isfinite(qd[j])):
                return f"{joint_name(self.robot, j)} state is not finite (q = {q[j]}, q̇ = {qd[j]})"
            if self.q_limit is not None and abs(q[j]) > self.q_limit:
                return (
                    f"{joint_name(self.robot, j)} angle {math.degrees(q[j]):.1f}° exceeds "
                    f"±{math.degrees(self.q_limit):.1f}°"
                )
            if self.qd_limit is not None and abs(qd[j]) > self.qd_limit:
                return f"{joint_name(self.robot, j)} rate {qd[j]:.3g} rad/s exceeds ±{self.qd_limit:.3g} rad/s"
        return "state outside its limits"

    def bad_commands(self, commands: np.ndarray, active: np.ndarray) -> np.ndarray | None:
        """Active runs with a non-finite commanded torque; None when all are finite (the fast path)."""
        if finite(commands):
            return None
        return active & ~np.isfinite(commands).all(axis=1)

    def command_reason(self, command: np.ndarray) -> str:
        joint = int(np.flatnonzero(~np.isfinite(command))[0])
        return f"the controller's torque for {joint_name(self.robot, joint)} is not finite"
