"""The actuator: commands delayed by whole control ticks, saturated at each joint's torque
limit, and written as motor commands τ/gear, held over the period (zero-order hold)."""

from __future__ import annotations

import numpy as np

from mrrsim.robot import RobotReadout


class Actuator:
    """A ring of ``delay_ticks + 1`` command slots per run; :meth:`slot` is tick k's to fill."""

    def __init__(self, delay_ticks: int, n_runs: int, robot: RobotReadout, ctrl: np.ndarray, act) -> None:
        self.delay = delay_ticks
        self.commands = np.zeros((delay_ticks + 1, n_runs, robot.n_joints))
        self.limit, self.gear = robot.torque_limit, robot.gear
        self.ctrl, self.act = ctrl, act

    def slot(self, k: int) -> np.ndarray:
        """The commands of tick k, (runs, J), N·m joint side, to be filled by the controllers."""
        return self.commands[k % len(self.commands)]

    def apply(self, k: int) -> np.ndarray:
        """Write tick k's motor commands (the command of tick k − delay, saturated); the applied τ."""
        delayed = (
            self.commands[(k - self.delay) % len(self.commands)] if k >= self.delay else np.zeros_like(self.slot(k))
        )
        tau = np.minimum(np.maximum(delayed, -self.limit), self.limit)
        self.ctrl[:, self.act] = tau / self.gear
        return tau
