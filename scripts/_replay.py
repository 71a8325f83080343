"""A closed loop's physics replayed open loop, for the benchmarks' "÷ replay" (imported by the scripts here)."""

from __future__ import annotations

import copy
from typing import Callable

import numpy as np
from mujoco.batch import Batch

from mrrsim.robot import RobotReadout


def open_loop(models, traces, observed, settings, threads: int) -> Callable[[], None]:
    """A function that steps in one Batch on ``threads`` threads (0: every CPU), as the loop
    steps them: each run's plant (``models[i]``, at ``settings.physics_dt``) from its trace's first
    state with the trace's applied torques, held over each control period; and, for each run in
    ``observed`` (indices), a copy of its model loaded every tick with the run's angle and
    estimated rate (the observer's estimate of the angle is not recorded) and the same motor
    commands, as the loop steps its rate observer's model copies. The loop's physics without the
    loop: no controller, no bookkeeping. Every trace must hold every tick."""
    models = [copy.copy(m) for m in models]
    for m in models:
        m.opt.timestep = settings.physics_dt
    robot = RobotReadout.from_model(models[0])
    n, observed = len(traces), np.asarray(observed, dtype=np.intp)
    simulations = models + [models[i] for i in observed]
    commands = np.stack([tr.tau / robot.gear for tr in traces], axis=1)
    angles = np.stack([traces[i].q for i in observed], axis=1) if observed.size else None
    rates = np.stack([traces[i].controller["qd_est"] for i in observed], axis=1) if observed.size else None

    def replay() -> None:
        batch = Batch(simulations[0], len(simulations), nthread=threads, persistent=True)
        batch.set_models(simulations)
        qpos, qvel, ctrl = batch.bind("qpos"), batch.bind("qvel"), batch.bind("ctrl")
        qpos[:n, robot.qpos_adr] = np.stack([tr.q[0] for tr in traces])
        qvel[:n, robot.dof_adr] = np.stack([tr.qd[0] for tr in traces])
        batch.forward()
        for k in range(len(commands)):
            ctrl[:n, robot.actuator_ids] = commands[k]
            if observed.size:
                qpos[n:, robot.qpos_adr], qvel[n:, robot.dof_adr], ctrl[n:] = angles[k], rates[k], ctrl[observed]
            batch.step(nstep=settings.substeps)

    return replay
