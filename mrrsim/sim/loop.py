"""The fixed-rate control loop: many runs of one robot model stepped in lock-step.

Every control period T the loop reads each run's joint angles, passes them through the run's
encoder, asks the run's :class:`~mrrsim.control.TrackingController` for τ, delays the command
by whole ticks if asked, saturates it at the joint's torque limit from the model, writes the
motor command τ/gear and the disturbance τ_d, and advances the physics T/dt steps with the
command held (zero-order hold). The runs share one ``mujoco.batch.Batch``, which steps them
on worker threads without the GIL.

A run whose state turns non-finite, leaves the configured limits, or that MuJoCo flags, stops
there: its trace ends at that tick with ``failure`` saying when and on which joint, and the
other runs go on.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from typing import Callable

import mujoco
import numpy as np
from mujoco.batch import Batch

from mrrsim.control import TrackingController
from mrrsim.robot import RobotReadout
from mrrsim.sim.disturbances import Disturbance, PayloadChange, disturbance_torque
from mrrsim.sim.sensors import Encoder
from mrrsim.sim.trace import Trace


@dataclasses.dataclass(frozen=True)
class LoopSettings:
    """Timing and safety limits of a run. ``control_period`` must be a whole multiple of ``physics_dt``."""

    duration: float
    physics_dt: float = 0.001
    control_period: float = 0.01
    delay_ticks: int = 0
    q_limit: float | None = None
    """|q| above this (rad) stops the run."""
    qd_limit: float | None = None
    """|q̇| above this (rad/s) stops the run."""

    def __post_init__(self) -> None:
        if not (self.physics_dt > 0 and self.control_period > 0 and self.duration > 0):
            raise ValueError("physics_dt, control_period and duration must be > 0")
        ratio = self.control_period / self.physics_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(
                f"control_period {self.control_period} s is not a whole multiple of physics_dt {self.physics_dt} s"
            )
        if self.delay_ticks < 0:
            raise ValueError(f"delay_ticks must be >= 0, got {self.delay_ticks}")

    @property
    def substeps(self) -> int:
        return int(round(self.control_period / self.physics_dt))

    @property
    def n_ticks(self) -> int:
        return int(math.floor(self.duration / self.control_period + 1e-9))


@dataclasses.dataclass
class Run:
    """One simulated experiment: its controller, sensor, disturbances and plant changes."""

    controller: TrackingController
    encoder: Encoder
    rng: np.random.Generator
    disturbances: tuple[Disturbance, ...] = ()
    payload_changes: tuple[PayloadChange, ...] = ()


def _joint_name(robot: RobotReadout, index: int) -> str:
    return f"joint {index + 1} ({robot.joints[index].module})"


def simulate(
    model: mujoco.MjModel,
    runs: list[Run],
    settings: LoopSettings,
    threads: int = 0,
    on_tick: Callable[[], None] | None = None,
) -> list[Trace]:
    """Run every ``run`` on ``model`` for ``settings.duration`` and return their traces.

    The model is copied (its timestep set to ``physics_dt``); the caller's is not changed.
    ``threads`` 0 lets MuJoCo use every CPU. ``on_tick`` is called after every control tick
    (for a progress bar).
    """
    model = copy.copy(model)
    model.opt.timestep = settings.physics_dt
    robot = RobotReadout.from_model(model)
    n_runs, n_joints, n_ticks, period = len(runs), robot.n_joints, settings.n_ticks, settings.control_period
    qadr, dadr, act = robot.qpos_adr, robot.dof_adr, robot.actuator_ids
    limit, gear = robot.torque_limit, robot.gear

    batch = Batch(model, n_runs, nthread=threads, persistent=True)
    qpos, qvel, ctrl, qfrc = (batch.bind(f) for f in ("qpos", "qvel", "ctrl", "qfrc_applied"))
    for i, run in enumerate(runs):  # the robot starts on its reference
        q0, qd0 = run.controller.reference(0.0)
        qpos[i, qadr], qvel[i, dadr] = q0, qd0
    batch.forward()
    for i, run in enumerate(runs):
        run.controller.reset(run.encoder(qpos[i, qadr]))

    record = {k: np.full((n_ticks, n_runs, n_joints), np.nan) for k in ("q", "qd", "q_meas", "q_d", "qd_d", "tau_cmd", "tau", "tau_d")}
    parts: list[dict[str, list[np.ndarray]]] = [{} for _ in runs]
    commands = np.zeros((settings.delay_ticks + 1, n_runs, n_joints))
    length = np.full(n_runs, n_ticks)
    failure: list[str | None] = [None] * n_runs
    active = np.ones(n_runs, dtype=bool)
    payload = _PayloadEditor(batch, model, robot)
    pending = [sorted(run.payload_changes, key=lambda c: c.time) for run in runs]

    for k in range(n_ticks):
        t = k * period
        q, qd = qpos[:, qadr].copy(), qvel[:, dadr].copy()
        for i in np.flatnonzero(active):
            reason = _check(q[i], qd[i], settings, robot, batch, i)
            if reason is not None:
                failure[i], length[i], active[i] = f"t = {t:.3f} s: {reason}", k, False
        if not active.any():
            break
        tau_d = np.zeros((n_runs, n_joints))
        for i in np.flatnonzero(active):
            run = runs[i]
            record["q_meas"][k, i] = run.encoder(q[i])
            commands[k % len(commands), i] = run.controller.step(t, record["q_meas"][k, i])
            for name, value in run.controller.last.items():
                parts[i].setdefault(name, []).append(np.asarray(value)[0])
            record["q_d"][k, i], record["qd_d"][k, i] = run.controller.reference(t)
            tau_d[i] = disturbance_torque(run.disturbances, n_joints, t, run.rng)
            while pending[i] and pending[i][0].time <= t + 1e-12:
                payload.set_mass(i, pending[i].pop(0).mass)
        delayed = commands[(k - settings.delay_ticks) % len(commands)] if k >= settings.delay_ticks else np.zeros_like(tau_d)
        tau = np.clip(delayed, -limit, limit)
        ctrl[:, act] = tau / gear
        qfrc[:, dadr] = tau_d
        record["q"][k], record["qd"][k] = q, qd
        record["tau_cmd"][k] = commands[k % len(commands)]
        record["tau"][k], record["tau_d"][k] = tau, tau_d
        batch.step(ids=np.flatnonzero(active), nstep=settings.substeps)
        if on_tick is not None:
            on_tick()

    t = np.arange(n_ticks) * period
    traces = []
    for i in range(n_runs):
        n = int(length[i])
        fields = {name: record[name][:n, i] for name in record}
        traces.append(Trace(t=t[:n], controller={k: np.stack(v[:n]) for k, v in parts[i].items()}, failure=failure[i], **fields))
    return traces


def _check(q, qd, settings: LoopSettings, robot: RobotReadout, batch: Batch, i: int) -> str | None:
    """Why run i must stop now, or None."""
    status = batch.error(i)
    if status:
        return f"MuJoCo: {status.strip()}"
    for j in range(len(q)):
        if not (np.isfinite(q[j]) and np.isfinite(qd[j])):
            return f"{_joint_name(robot, j)} state is not finite (q = {q[j]}, q̇ = {qd[j]})"
        if settings.q_limit is not None and abs(q[j]) > settings.q_limit:
            return f"{_joint_name(robot, j)} angle {math.degrees(q[j]):.1f}° exceeds ±{math.degrees(settings.q_limit):.1f}°"
        if settings.qd_limit is not None and abs(qd[j]) > settings.qd_limit:
            return f"{_joint_name(robot, j)} rate {qd[j]:.3g} rad/s exceeds ±{settings.qd_limit:.3g} rad/s"
    return None


class _PayloadEditor:
    """Change one run's payload mass in the batch: body mass, and inertia scaled with it."""

    def __init__(self, batch: Batch, model: mujoco.MjModel, robot: RobotReadout) -> None:
        self.batch = batch
        if not robot.payload_geoms:
            self.body = None
            return
        geom = next(iter(robot.payload_geoms.values()))
        self.body = int(model.geom_bodyid[geom])
        # The payload module is one box: its inertia per kg about its centre follows from its size.
        a, b, c = (2 * model.geom_size[geom]) ** 2
        self.inertia_per_kg = np.array([b + c, a + c, a + b]) / 12.0
        self.mass = self.inertia = None

    def set_mass(self, run: int, mass: float) -> None:
        if self.body is None:
            raise ValueError("a payload change was scheduled, but the robot has no payload module")
        if self.mass is None:
            self.mass, self.inertia = self.batch.expand("body_mass"), self.batch.expand("body_inertia")
        self.mass[run, self.body] = mass
        self.inertia[run, self.body] = mass * self.inertia_per_kg
        self.batch.set_const(ids=[run])
