"""The actuator: commands delayed by whole control ticks, saturated at each joint's torque
limit, and written as motor commands τ/gear, held over the period (zero-order hold)."""

from __future__ import annotations

import numpy as np

from mrrsim.robot import RobotReadout
from mrrsim.sim.kernels import actuate, settled


class Actuator:
    """A ring of ``delay_ticks + 1`` command slots per run; :meth:`slot` is tick k's to fill."""

    def __init__(self, delay_ticks: int, n_runs: int, robot: RobotReadout, ctrl: np.ndarray, act) -> None:
        self.delay = delay_ticks
        self.commands = np.zeros((delay_ticks + 1, n_runs, robot.n_joints))
        self.limit, self.gear = np.asarray(robot.torque_limit, dtype=float), np.asarray(robot.gear, dtype=float)
        self.ctrl, self._tau, self._zero = ctrl, np.zeros((n_runs, robot.n_joints)), np.zeros((n_runs, robot.n_joints))
        self._act = np.arange(ctrl.shape[1], dtype=np.intp)[act]

    def slot(self, k: int) -> np.ndarray:
        """The commands of tick k, (runs, J), N·m joint side, to be filled by the controllers."""
        return self.commands[k % len(self.commands)]

    def delayed(self, k: int) -> np.ndarray:
        """The command applied at tick k: tick k − delay's (zero before the first)."""
        return self.commands[(k - self.delay) % len(self.commands)] if k >= self.delay else self._zero

    def apply(self, k: int) -> np.ndarray:
        """Write tick k's motor commands (the command of tick k − delay, saturated); the applied τ."""
        # saturation and τ/gear, compiled
        actuate(self.delayed(k), self.limit, self.gear, self.ctrl, self._act, self._tau)
        return self._tau

    def apply_recorded(self, k: int, q: np.ndarray, qd: np.ndarray, slots: tuple[np.ndarray, ...]) -> bool:
        """:meth:`apply` with the tick's true state q, q̇ and its commanded and applied torques
        written into the record's ``slots`` (:meth:`~mrrsim.sim.buffers.TraceBuffers.plant_slots`),
        in one compiled call (:func:`~mrrsim.sim.kernels.settled`); False, with nothing done, if a
        command of tick k is not finite."""
        actuation = self.delayed(k), self.limit, self.gear, self.ctrl, self._act, self._tau
        return settled(self.slot(k), *actuation, q, qd, *slots)
