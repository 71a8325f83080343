"""Plant events: each run's disturbance torques τ_d (4.8) and its scheduled payload changes."""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco.batch import Batch

from mrrsim.config.experiment import DisturbanceConfig
from mrrsim.robot import RobotReadout


def disturbance_torque(
    disturbances: tuple[DisturbanceConfig, ...], n_joints: int, t: float, rng: np.random.Generator
) -> np.ndarray:
    """Σ τ_d of every disturbance at time t, shape (J,), N·m."""
    tau = np.zeros(n_joints)
    for d in disturbances:
        tau[d.joint - 1] += d.torque(t, rng)
    return tau


class PlantEvents:
    """τ_d per run each tick, and payload masses changed at their times (the run's own model;
    ``others``, the models of the batch's simulations after the runs', stay as they are)."""

    def __init__(
        self,
        runs,
        batch: Batch,
        models: list[mujoco.MjModel],
        others: list[mujoco.MjModel],
        robot: RobotReadout,
        qfrc,
        dadr,
    ) -> None:
        self.runs, self.batch, self.models, self.others, self.robot = runs, batch, models, others, robot
        self.qfrc, self.dadr = qfrc, dadr
        self.pending = [sorted(run.payload_changes, key=lambda c: c.time) for run in runs]
        self.disturbed = any(run.disturbances for run in runs)
        self.scheduled = any(self.pending)
        self.tau_d = np.zeros((len(runs), robot.n_joints))

    def advance(self, t: float, ids: np.ndarray) -> None:
        """The active runs' τ_d at time t, and the payload changes due by then."""
        if not (self.disturbed or self.scheduled):
            return
        changed = False
        for i in ids:
            run = self.runs[i]
            if self.disturbed:
                self.tau_d[i] = disturbance_torque(run.disturbances, self.robot.n_joints, t, run.rng)
            while self.pending[i] and self.pending[i][0].time <= t + 1e-12:
                self.robot.set_payload_mass(self.models[i], self.pending[i].pop(0).mass)
                changed = True
        if changed:
            self.batch.set_models(self.models + self.others)
        self.scheduled = any(self.pending)

    def apply(self) -> np.ndarray | None:
        """Write τ_d as applied joint forces; the τ_d written, or None without disturbances."""
        if not self.disturbed:
            return None
        self.qfrc[:, self.dadr] = self.tau_d
        return self.tau_d
