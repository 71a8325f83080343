"""The fixed-rate control loop: many runs of one robot model stepped in lock-step.

Every control period T the loop reads each run's joint angles, passes them through the run's
encoder, asks the run's :class:`~mrrsim.control.TrackingController` for τ, delays the command
by whole ticks if asked, saturates it at the joint's torque limit from the model, writes the
motor command τ/gear and the disturbance τ_d, and advances the physics T/dt steps with the
command held (zero-order hold). The runs share one ``mujoco.batch.Batch``, which steps them
on worker threads without the GIL.

A run whose state or commanded torque turns non-finite, or whose state leaves the configured
limits, stops there: its trace ends at that tick with ``failure`` saying when and on which joint, and the
other runs go on.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from typing import Callable, Sequence

import mujoco
import numpy as np
from mujoco.batch import Batch

from mrrsim.config.experiment import substeps_per_period
from mrrsim.control import TrackingController
from mrrsim.control.stack import as_slice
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
        if not self.duration > 0:
            raise ValueError("duration must be > 0")
        substeps_per_period(self.control_period, self.physics_dt)
        if self.delay_ticks < 0:
            raise ValueError(f"delay_ticks must be >= 0, got {self.delay_ticks}")

    @property
    def substeps(self) -> int:
        return substeps_per_period(self.control_period, self.physics_dt)

    @property
    def n_ticks(self) -> int:
        return int(math.floor(self.duration / self.control_period + 1e-9))


@dataclasses.dataclass
class Run:
    """One simulated experiment: its controller, sensor, disturbances and plant changes.

    Runs that share one :class:`TrackingController` object form a group: the loop calls it
    once per tick with their angles stacked in order of appearance (a batch-first law sees
    one row per run), so that many runs cost one vectorised controller call.
    """

    controller: TrackingController
    encoder: Encoder
    rng: np.random.Generator
    disturbances: tuple[Disturbance, ...] = ()
    payload_changes: tuple[PayloadChange, ...] = ()


#: Controller outputs that the Trace records in its own fields.
_IN_TRACE = frozenset({"q_d", "qd_d", "tau"})


def _joint_name(robot: RobotReadout, index: int) -> str:
    return f"joint {index + 1} ({robot.joints[index].module})"


def simulate(
    model: mujoco.MjModel | Sequence[mujoco.MjModel],
    runs: list[Run],
    settings: LoopSettings,
    threads: int = 0,
    on_tick: Callable[[], None] | None = None,
    on_block: Callable[[list[Trace]], None] | None = None,
    block_ticks: int = 3000,
    keep_internals: bool = True,
) -> list[Trace]:
    """Run every ``run`` for ``settings.duration`` and return their traces, in order.

    ``model`` is one model for every run, or one per run; models of different runs must share
    their structure (as the parallel and perpendicular robots do: the same modules mounted
    differently), since they step in one ``mujoco.batch.Batch``. The models are copied, one
    per run, with the timestep set to ``physics_dt``; the caller's are not changed.
    ``threads`` 0 lets MuJoCo use every CPU. ``on_tick`` is called after every control tick
    (for a progress bar).

    ``on_block`` receives the new ticks of every run (one :class:`Trace` per run, in order, each
    holding ticks ``[start, stop)`` of the run, empty once it has stopped) every ``block_ticks``
    ticks, and once more when the loop ends, however it ends: an exception or a
    ``KeyboardInterrupt`` mid-run first hands every completed tick to ``on_block`` and then
    propagates. That is what lets a recorder stream a run to disk and leave it readable when the
    run is interrupted.

    ``keep_internals`` False leaves the controllers' internals (Θ, firing strengths, …) out of the
    traces, whose ``controller`` is then empty: what a sweep that keeps only metrics wants, as
    they are most of a trace's memory.
    """
    if block_ticks < 1:
        raise ValueError(f"block_ticks must be >= 1, got {block_ticks}")
    sources = [model] * len(runs) if isinstance(model, mujoco.MjModel) else list(model)
    if len(sources) != len(runs) or not runs:
        raise ValueError(f"need one model per run (or one for all): {len(sources)} models for {len(runs)} runs")
    models = [copy.copy(m) for m in sources]
    for m in models:
        m.opt.timestep = settings.physics_dt
        # Without this MuJoCo silently resets a diverged simulation to its initial state, which
        # would hide the divergence from the checks below.
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    robot = RobotReadout.from_model(models[0])
    n_runs, n_joints, n_ticks, period = len(runs), robot.n_joints, settings.n_ticks, settings.control_period
    substeps = settings.substeps
    qadr, dadr, act = (as_slice(a) for a in (robot.qpos_adr, robot.dof_adr, robot.actuator_ids))
    limit, gear = robot.torque_limit, robot.gear

    batch = Batch(models[0], n_runs, nthread=threads, persistent=True)
    try:
        batch.set_models(models)
    except ValueError as err:
        raise ValueError(f"the runs' models do not share one structure: {err}") from None
    qpos, qvel, ctrl, qfrc = (batch.bind(f) for f in ("qpos", "qvel", "ctrl", "qfrc_applied"))

    groups: dict[int, list[int]] = {}
    for i, run in enumerate(runs):
        groups.setdefault(id(run.controller), []).append(i)
    members = [as_slice(np.array(g)) for g in groups.values()]
    controllers = [runs[g[0]].controller for g in groups.values()]
    measure = [Encoder.for_rows([runs[i].encoder for i in g]) for g in groups.values()]
    row_of = np.empty(n_runs, dtype=np.intp)
    group_of = np.empty(n_runs, dtype=np.intp)
    for g, rows in enumerate(groups.values()):
        group_of[rows], row_of[rows] = g, np.arange(len(rows))

    for controller, rows in zip(controllers, members):  # the robots start on their reference
        q0, qd0 = controller.reference(0.0)
        for i in np.arange(n_runs)[rows]:
            qpos[i, qadr], qvel[i, dadr] = q0, qd0
    batch.forward()
    for controller, rows, sense in zip(controllers, members, measure):
        controller.reset(sense(qpos[rows][:, qadr]))

    record = {
        k: np.full((n_ticks, n_runs, n_joints), np.nan) for k in ("q", "qd", "q_meas", "q_d", "qd_d", "tau_cmd", "tau")
    }
    record["tau_d"] = np.zeros((n_ticks, n_runs, n_joints))
    internals: list[dict[str, np.ndarray]] = [{} for _ in controllers]  # key -> (ticks, rows, ...)
    commands = np.zeros((settings.delay_ticks + 1, n_runs, n_joints))
    length = np.full(n_runs, n_ticks)
    failure: list[str | None] = [None] * n_runs
    active = np.ones(n_runs, dtype=bool)
    ids = np.arange(n_runs)
    payload = _PayloadEditor(batch, models, robot)
    pending = [sorted(run.payload_changes, key=lambda c: c.time) for run in runs]
    disturbed = any(run.disturbances for run in runs)
    scheduled = any(pending)
    tau_d = np.zeros((n_runs, n_joints))

    def stop(which: np.ndarray, reason: Callable[[int], str]) -> np.ndarray:
        """Stop the runs in ``which`` at the current tick; the ids of those still active."""
        for i in np.flatnonzero(which):
            failure[i], length[i], active[i] = f"t = {t:.3f} s: {reason(i)}", k, False
        return np.flatnonzero(active)

    t_ticks = np.arange(n_ticks) * period

    def traces_of(start: int, stop: int) -> list[Trace]:
        """Every run's ticks [start, stop), cut at the tick where the run stopped."""
        out = []
        for i in range(n_runs):
            span = slice(start, max(start, min(stop, int(length[i]))))
            fields = {name: record[name][span, i] for name in record}
            # Internals a group shares have one row (the reference): every run takes row 0 of those.
            # A stack of laws reports some internals for some of its rows only.
            meaningful = controllers[group_of[i]].row_parts(int(row_of[i]))
            controller = {
                key: v[span, row_of[i] if v.shape[1] > 1 else 0]
                for key, v in internals[group_of[i]].items()
                if meaningful is None or key in meaningful
            }
            ended = failure[i] if length[i] <= stop else None
            out.append(Trace(t=t_ticks[span], controller=controller, failure=ended, **fields))
        return out

    done = flushed = 0  # ticks completely recorded; ticks handed to on_block

    def flush() -> None:
        nonlocal flushed
        if on_block is not None and done > flushed:
            start, flushed = flushed, done
            on_block(traces_of(start, done))

    try:
        for k in range(n_ticks):
            t = k * period
            q, qd = qpos[:, qadr], qvel[:, dadr]
            healthy = _healthy(q, qd, settings)
            unhealthy = None if healthy.all() else active & ~healthy
            if unhealthy is not None and unhealthy.any():
                ids = stop(unhealthy, lambda i: _reason(q[i], qd[i], settings, robot))
                if not ids.size:
                    break
            slot = commands[k % len(commands)]
            for g, (controller, rows, sense) in enumerate(zip(controllers, members, measure)):
                q_meas = sense(q[rows])
                slot[rows] = controller.step(t, q_meas)
                last = controller.last
                if (
                    keep_internals and not internals[g]
                ):  # what the Trace already holds (q_d, qd_d, tau) is not kept twice
                    internals[g] = {
                        key: np.full((n_ticks,) + np.shape(v), np.nan)
                        for key, v in last.items()
                        if key not in _IN_TRACE
                    }
                for key, buffer in internals[g].items():
                    buffer[k] = last[key]
                record["q_meas"][k, rows], record["q_d"][k, rows], record["qd_d"][k, rows] = (
                    q_meas,
                    last["q_d"],
                    last["qd_d"],
                )
            if disturbed or scheduled:
                for i in ids:
                    run = runs[i]
                    if disturbed:
                        tau_d[i] = disturbance_torque(run.disturbances, n_joints, t, run.rng)
                    while pending[i] and pending[i][0].time <= t + 1e-12:
                        payload.set_mass(i, pending[i].pop(0).mass)
                scheduled = any(pending)
            non_finite = None if np.isfinite(slot.sum()) else active & ~np.isfinite(slot).all(axis=1)
            if non_finite is not None and non_finite.any():  # MuJoCo would zero a NaN control silently
                ids = stop(
                    non_finite,
                    lambda i: (
                        f"the controller's torque for {_joint_name(robot, int(np.flatnonzero(~np.isfinite(slot[i]))[0]))} is not finite"
                    ),
                )
                slot[non_finite] = 0.0
                if not ids.size:
                    break
            delayed = (
                commands[(k - settings.delay_ticks) % len(commands)]
                if k >= settings.delay_ticks
                else np.zeros_like(slot)
            )
            tau = np.minimum(np.maximum(delayed, -limit), limit)
            ctrl[:, act] = tau / gear
            if disturbed:
                qfrc[:, dadr] = tau_d
                record["tau_d"][k] = tau_d
            record["q"][k], record["qd"][k], record["tau_cmd"][k], record["tau"][k] = q, qd, slot, tau
            done = k + 1
            batch.step(ids=None if ids.size == n_runs else ids, nstep=substeps)
            if on_tick is not None:
                on_tick()
            if done - flushed >= block_ticks:
                flush()
    finally:
        flush()
    return traces_of(0, n_ticks)


def _healthy(q: np.ndarray, qd: np.ndarray, settings: LoopSettings) -> np.ndarray:
    """Per run: every joint's state finite and inside the limits (NaN fails every comparison)."""
    q_ok = np.abs(q) <= settings.q_limit if settings.q_limit is not None else np.isfinite(q)
    qd_ok = np.abs(qd) <= settings.qd_limit if settings.qd_limit is not None else np.isfinite(qd)
    return (q_ok & qd_ok).all(axis=1)


def _reason(q, qd, settings: LoopSettings, robot: RobotReadout) -> str:
    """Why a run whose state is not healthy must stop: the first offending joint."""
    for j in range(len(q)):
        if not (np.isfinite(q[j]) and np.isfinite(qd[j])):
            return f"{_joint_name(robot, j)} state is not finite (q = {q[j]}, q̇ = {qd[j]})"
        if settings.q_limit is not None and abs(q[j]) > settings.q_limit:
            return f"{_joint_name(robot, j)} angle {math.degrees(q[j]):.1f}° exceeds ±{math.degrees(settings.q_limit):.1f}°"
        if settings.qd_limit is not None and abs(qd[j]) > settings.qd_limit:
            return f"{_joint_name(robot, j)} rate {qd[j]:.3g} rad/s exceeds ±{settings.qd_limit:.3g} rad/s"
    return "state outside its limits"


class _PayloadEditor:
    """Change one run's payload mass: its model's body mass, and inertia scaled with it."""

    def __init__(self, batch: Batch, models: list[mujoco.MjModel], robot: RobotReadout) -> None:
        self.batch, self.models = batch, models
        self.body = None
        if robot.payload_geoms:
            geom = next(iter(robot.payload_geoms.values()))
            self.body = int(models[0].geom_bodyid[geom])
            # The payload module is one box: its inertia per kg about its centre follows from its size.
            a, b, c = (2 * models[0].geom_size[geom]) ** 2
            self.inertia_per_kg = np.array([b + c, a + c, a + b]) / 12.0

    def set_mass(self, run: int, mass: float) -> None:
        if self.body is None:
            raise ValueError("a payload change was scheduled, but the robot has no payload module")
        model = self.models[run]
        model.body_mass[self.body] = mass
        model.body_inertia[self.body] = mass * self.inertia_per_kg
        mujoco.mj_setConst(model, mujoco.MjData(model))
        self.batch.set_models(self.models)
