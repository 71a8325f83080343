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

The parts, each with one job: :class:`~mrrsim.sim.groups.ControllerGroups` (the controllers),
:class:`~mrrsim.sim.actuator.Actuator` (delay and saturation), :class:`~mrrsim.sim.events.PlantEvents`
(disturbances and payload changes), :class:`~mrrsim.sim.health.HealthCheck` (when a run must
stop) and :class:`~mrrsim.sim.buffers.TraceBuffers` with its :class:`~mrrsim.sim.buffers.BlockStream`
(the record, and the blocks streamed to a recorder). The health checks' fast path, the encoders'
readings (counts and noise, the noise drawn ahead in blocks), the observer's correction and
loading, the actuator with the record's writes of the tick, and the record's gather of the
controllers' series are compiled (:mod:`mrrsim.sim.kernels`), as the controllers are
(:mod:`mrrsim.control.kernels`). A model-based rate observer's model copies are simulations of
the same Batch, after the runs': a tick is the controllers' calls, a few compiled calls, and one
``Batch.step`` (``tests/oracles/loop.py`` writes the same loop out run by run, and the loop is
held to it bit for bit).
"""

from __future__ import annotations

import collections
import copy
import dataclasses
from typing import Callable, Sequence

import mujoco
import numpy as np
from mujoco.batch import Batch

from mrrsim.config.experiment import DisturbanceConfig, PayloadChangeConfig, SimConfig
from mrrsim.control import TrackingController
from mrrsim.control.workspace import as_slice
from mrrsim.robot import RobotReadout
from mrrsim.sim.actuator import Actuator
from mrrsim.sim.buffers import BlockStream, KeptTraces, TraceBuffers
from mrrsim.sim.events import PlantEvents
from mrrsim.sim.groups import ControllerGroups
from mrrsim.sim.health import HealthCheck
from mrrsim.sim.model_terms import supply
from mrrsim.sim.observer import RateObserver
from mrrsim.sim.sensors import Encoder
from mrrsim.sim.trace import Trace


@dataclasses.dataclass
class Run:
    """One simulated experiment: its controller, sensor, disturbances and plant changes.

    Runs that share one :class:`TrackingController` object form a group: the loop calls it
    once per tick with their angles stacked in order of appearance (a batch-first law sees
    one row per run), so that many runs cost one vectorised controller call.
    """

    controller: TrackingController
    """The run's controller; runs that share one object are one group."""
    encoder: Encoder
    """Its encoder."""
    rng: np.random.Generator
    """Its generator for noisy disturbances."""
    disturbances: tuple[DisturbanceConfig, ...] = ()
    """Its disturbance torques τ_d (4.8)."""
    payload_changes: tuple[PayloadChangeConfig, ...] = ()
    """Its payload's scheduled masses."""
    observer_gains: tuple[float, float, float] | None = None
    """(L_q, L_v, L_a): the run's rate comes from a model-based observer (:mod:`mrrsim.sim.observer`)
    on a copy of its model, corrected with these gains; None: the controller estimates it."""
    control_model: mujoco.MjModel | None = None
    """The robot model the run's controller holds, for a law that needs model terms
    (:mod:`mrrsim.sim.model_terms`); None: its law needs none."""


def simulate(
    model: mujoco.MjModel | Sequence[mujoco.MjModel],
    runs: list[Run],
    settings: SimConfig,
    threads: int | None = None,
    on_tick: Callable[[], None] | None = None,
    on_block: Callable[[list[Trace]], None] | None = None,
    block_ticks: int = 3000,
    keep_every: int | None = 1,
) -> list[Trace]:
    """Run every ``run`` for ``settings.duration`` and return their traces, in order.

    The models are copied, one per run, with the timestep set to ``physics_dt``; the caller's are
    not changed. An exception or a ``KeyboardInterrupt`` mid-run first hands every completed tick
    to ``on_block`` and then propagates: that is what lets a recorder stream a run to disk and
    leave it readable when the run is interrupted.

    Parameters
    ----------
    model
        One model for every run, or one per run; models of different runs must share their
        structure (as the parallel and perpendicular robots do: the same modules mounted
        differently), since they step in one ``mujoco.batch.Batch``.
    runs
        The runs, each with its controller, encoder and plant changes.
    settings
        The loop's timing and safety limits (``sim:`` of a config).
    threads
        MuJoCo's physics threads; None: ``settings.threads``; 0: every CPU.
    on_tick
        Called after every control tick (for a progress bar).
    on_block
        Receives the new ticks of every run (one :class:`Trace` per run, in order, each holding
        ticks ``[start, stop)`` of the run, empty once it has stopped) every ``block_ticks`` ticks,
        and once more when the loop ends, however it ends. The arrays handed on are never written
        again, so they may be kept.
    block_ticks
        Ticks per block handed to ``on_block``.
    keep_every
        Which ticks the returned traces hold: 1, all of them; k > 1, ticks 0, k, 2k, … (a
        decimated trace, for figures); None, none (each trace empty but for its ``failure``). With
        anything but 1 the loop's record holds one block, reused, so that memory does not grow with
        the run's length: what must see every tick (streaming metrics, a recorder) takes it from
        ``on_block``.
    """
    full = keep_every == 1
    if block_ticks < 1:
        raise ValueError(f"block_ticks must be >= 1, got {block_ticks}")
    _check_generators(runs)
    capacity = settings.n_ticks if full else min(block_ticks, settings.n_ticks)
    loop = _Loop(_copies(model, runs, settings), runs, settings, threads, capacity)
    kept = None if full or keep_every is None else KeptTraces(keep_every)
    stream = BlockStream(loop.buffers, on_block, block_ticks, kept)
    try:
        for k in range(settings.n_ticks):
            if not loop.control(k):
                break
            stream.recorded(k)
            loop.advance()
            if on_tick is not None:
                on_tick()
            stream.hand_on_if_full()
    finally:
        stream.flush()
    if full:
        return loop.buffers.traces(0, settings.n_ticks)
    if kept is None or not kept.pieces:  # nothing kept, or no tick ran: each run's failure alone
        return loop.buffers.traces(stream.done, stream.done)
    return kept.traces()


def _check_generators(runs: list[Run]) -> None:
    """Every noisy encoder's generator is its own: the loop draws its noise ahead of the readings
    (:class:`~mrrsim.sim.sensors.RowEncoders`), which a generator shared would reorder."""
    noisy = collections.Counter(id(run.encoder.rng) for run in runs if run.encoder.noise_std > 0)
    others = {id(run.rng) for run in runs}
    for i, run in enumerate(runs):
        mine = id(run.encoder.rng)
        if run.encoder.noise_std > 0 and (noisy[mine] > 1 or mine in others):
            raise ValueError(f"run {i}: its noisy encoder shares its random generator; give each encoder its own")


def _copies(model, runs: list[Run], settings: SimConfig) -> list[mujoco.MjModel]:
    """One copy of the model per run, at the loop's timestep, that never resets itself."""
    sources = [model] * len(runs) if isinstance(model, mujoco.MjModel) else list(model)
    if len(sources) != len(runs) or not runs:
        raise ValueError(f"need one model per run (or one for all): {len(sources)} models for {len(runs)} runs")
    models = [copy.copy(m) for m in sources]
    for m in models:
        m.opt.timestep = settings.physics_dt
        # Without this MuJoCo silently resets a diverged simulation to its initial state, which
        # would hide the divergence from the health checks.
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    return models


class _Loop:
    """The loop's parts around one Batch; :meth:`control` and :meth:`advance` make one control period."""

    def __init__(self, models: list[mujoco.MjModel], runs: list[Run], settings: SimConfig, threads, capacity: int):
        robot = RobotReadout.from_model(models[0])
        nthread = settings.threads if threads is None else threads
        n = self.n_runs = len(runs)
        observed = np.array([i for i, run in enumerate(runs) if run.observer_gains is not None], dtype=np.intp)
        # The observer's model copies, as the runs start (before any payload change), are
        # simulations of the same Batch after the plant's: one step call a tick advances both.
        copies = [copy.copy(models[i]) for i in observed]
        self.batch = Batch(models[0], n + len(copies), nthread=nthread, persistent=True)
        try:
            self.batch.set_models(models + copies)
        except ValueError as err:
            raise ValueError(f"the runs' models do not share one structure: {err}") from None
        qpos, qvel, ctrl, qfrc = (self.batch.bind(f) for f in ("qpos", "qvel", "ctrl", "qfrc_applied"))
        self.qadr, self.dadr, act = (as_slice(a) for a in (robot.qpos_adr, robot.dof_adr, robot.actuator_ids))
        self.q, self.qd = qpos[:n, self.qadr], qvel[:n, self.dadr]  # live views of the runs' joints' state
        self.period, self.substeps = settings.control_period, settings.substeps
        self.groups = ControllerGroups(runs)
        self.groups.start(qpos[:n], qvel[:n], self.qadr, self.dadr)
        self.batch.forward(ids=np.arange(n))
        self.observer = None
        if observed.size:
            gains = np.array([runs[i].observer_gains for i in observed])
            self.observer = RateObserver(
                observed, n, gains, self.period, qpos[n:], qvel[n:], ctrl[n:], self.qadr, self.dadr
            )
        self.groups.reset(self.q, self.observer)
        self.model_terms = supply(self.groups, runs)  # one thread: for a few small models a pool costs more than it saves
        self.actuator = Actuator(settings.delay_ticks, n, robot, ctrl[:n], act)
        self.events = PlantEvents(runs, self.batch, models, copies, robot, qfrc[:n], self.dadr)
        self.health = HealthCheck(settings, robot)
        self.buffers = TraceBuffers(settings.n_ticks, capacity, n, robot.n_joints, self.period, self.groups)
        self.predictors = np.arange(n, n + len(copies))  # the copies' simulations, always stepped
        self._active(np.arange(n))

    def _active(self, ids: np.ndarray) -> None:
        """The runs still going, ``ids``, and the simulations each step advances: theirs and every
        observer copy's (None: all)."""
        self.ids = ids
        self.stepped = None if ids.size == self.n_runs else np.concatenate([ids, self.predictors])

    def control(self, k: int) -> bool:
        """Control tick k: check, measure, command, actuate, record; False once every run has stopped."""
        q, qd, buffers = self.q, self.qd, self.buffers
        sick = self.health.unhealthy(q, qd, buffers.active)
        if sick is not None and sick.any():
            self._active(buffers.stop(sick, k, lambda i: self.health.state_reason(q[i], qd[i])))
            if not self.ids.size:
                return False
        commands = self.actuator.slot(k)
        self.groups.step(k, k * self.period, q, commands, buffers.group_tick)
        self.events.advance(k * self.period, self.ids)
        if not self.actuator.apply_recorded(k, q, qd, buffers.plant_slots(k)):  # a command is not finite
            bad = self.health.bad_commands(commands, buffers.active)
            if bad is not None and bad.any():
                self._active(buffers.stop(bad, k, lambda i: self.health.command_reason(commands[i])))
                commands[bad] = 0.0
                if not self.ids.size:
                    return False
            buffers.plant_tick(k, q, qd, commands, self.actuator.apply(k))
        buffers.disturbance_tick(k, self.events.apply())
        if self.observer is not None:
            self.observer.predict(self.actuator.ctrl)
        return True

    def advance(self) -> None:
        """The physics of one control period for the active runs and every prediction of the
        observer, with the commands held."""
        self.batch.step(ids=self.stepped, nstep=self.substeps)
