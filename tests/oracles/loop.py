"""The closed loop written out run by run with MjData and mj_step: the oracle that mrrsim.sim.simulate is held to.

Each run has an MjData of its own, and an observed run a second one for its observer's model copy.
Every control tick reads the run's joints, rounds them to the encoder's counts and adds noise drawn
per reading (J numbers) from the encoder's generator, corrects the observer, calls the run's
controller with its group's rows stacked in run order (as the loop groups runs that share one),
gives a controller whose law needs the robot's model terms its own (:class:`ModelOracle`),
applies the command of ``delay`` ticks before, saturated, with the disturbance τ_d as applied joint
forces, loads the observer's copy with its estimate and the same motor commands, and steps every
MjData T/dt times. It shares no code with ``mrrsim.sim``: the controllers, the robot's readout and
``set_payload_mass`` are used as black boxes, and the rest is MuJoCo and NumPy. Health checks are
left out: the runs compared with it must not stop.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from mrrsim.robot import RobotReadout


def _reading(encoder, q: np.ndarray) -> np.ndarray:
    """The encoder's reading of q (J,): its counts, then noise drawn now."""
    value = q if encoder.resolution is None else encoder.resolution * np.round(q / encoder.resolution)
    return value + encoder.rng.normal(0.0, encoder.noise_std, size=q.shape) if encoder.noise_std > 0 else value


def _disturbance(run, n_joints: int, t: float) -> np.ndarray:
    """Σ τ_d (J,) at time t, the noise drawn from the run's generator in the disturbances' order."""
    tau = np.zeros(n_joints)
    for d in run.disturbances:
        if t < d.start:
            continue
        if d.kind == "step":
            tau[d.joint - 1] += d.magnitude
        elif d.kind == "sine":
            tau[d.joint - 1] += d.magnitude * np.sin(2 * np.pi * d.frequency_hz * t)
        else:
            tau[d.joint - 1] += run.rng.normal(0.0, d.magnitude)
    return tau


class ModelOracle:
    """A controller's model terms, row by row with MjData and mj_forward on the run's own
    ``control_model``: M by mj_fullM, c + g as qfrc_bias, g as qfrc_bias at zero velocity, and the
    friction coefficients from dof_frictionloss and dof_damping (mrrsim.control.model_terms)."""

    def __init__(self, runner, models, qadr, dadr) -> None:
        self.runner, self.models, self.qadr, self.dadr = runner, models, qadr, dadr
        self.data = [mujoco.MjData(m) for m in models]
        for b, m in zip(runner.model_rows, models):
            runner.terms["friction"][b] = np.stack([m.dof_frictionloss[dadr], m.dof_damping[dadr]], axis=-1)

    def __call__(self, q, qd) -> None:
        terms, dadr = self.runner.terms, self.dadr
        for b, model, data in zip(self.runner.model_rows, self.models, self.data):
            full = np.zeros((model.nv, model.nv))
            data.qpos[self.qadr], data.qvel[dadr] = q[b], qd[b]
            mujoco.mj_forward(model, data)
            mujoco.mj_fullM(model, data, full)
            terms["mass"][b], terms["bias"][b] = full[np.ix_(dadr, dadr)], data.qfrc_bias[dadr]
            data.qvel[dadr] = 0.0
            mujoco.mj_forward(model, data)
            terms["gravity"][b] = data.qfrc_bias[dadr]


def closed_loop(models, runs, settings) -> list[dict[str, np.ndarray]]:
    """Simulate ``runs`` (one model each) for ``settings``; per run its q, q̇, q_meas, commanded and
    applied τ, τ_d (ticks, J), and the observer's q̂̇ where it is observed."""
    robot = RobotReadout.from_model(models[0])
    n_joints, period, substeps = robot.n_joints, settings.control_period, settings.substeps
    qadr, dadr, act = (np.asarray(a) for a in (robot.qpos_adr, robot.dof_adr, robot.actuator_ids))
    gear, limit = np.asarray(robot.gear, dtype=float), np.asarray(robot.torque_limit, dtype=float)
    models = [copy.copy(m) for m in models]
    for m in models:
        m.opt.timestep = settings.physics_dt
        m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
    plants = [mujoco.MjData(m) for m in models]
    observers = {i: copy.copy(models[i]) for i, run in enumerate(runs) if run.observer_gains is not None}
    copies = {i: mujoco.MjData(m) for i, m in observers.items()}
    groups: dict[int, list[int]] = {}
    for i, run in enumerate(runs):
        groups.setdefault(id(run.controller), []).append(i)

    hat = {i: {"q": np.zeros(n_joints), "qd": np.zeros(n_joints), "a": np.zeros(n_joints)} for i in copies}
    for rows in groups.values():
        controller = runs[rows[0]].controller
        q0, qd0 = controller.reference(0.0)
        for i in rows:
            plants[i].qpos[qadr], plants[i].qvel[dadr] = q0, qd0
            mujoco.mj_forward(models[i], plants[i])
        controller.reset(np.stack([_reading(runs[i].encoder, plants[i].qpos[qadr]) for i in rows]))
        if controller.model_terms:
            own = [runs[rows[b]].control_model for b in controller.runner.model_rows]
            controller.supply(ModelOracle(controller.runner, own, qadr, dadr))
        for i in set(rows) & set(copies):
            hat[i]["qd"] = np.broadcast_to(qd0, n_joints).astype(float)

    pending = [sorted(run.payload_changes, key=lambda c: c.time) for run in runs]
    ticks = settings.n_ticks
    out = [
        {key: np.zeros((ticks, n_joints)) for key in ("q", "qd", "q_meas", "tau_cmd", "tau", "tau_d", "qd_est")}
        for _ in runs
    ]
    commands = np.zeros((ticks, len(runs), n_joints))
    for k in range(ticks):
        t = k * period
        for rows in groups.values():
            q_meas = np.stack([_reading(runs[i].encoder, plants[i].qpos[qadr]) for i in rows])
            rate = None
            if rows[0] in copies:
                rate = np.empty_like(q_meas)
                for b, i in enumerate(rows):
                    h, gains = hat[i], runs[i].observer_gains
                    if k == 0:
                        h["q"] = q_meas[b].copy()
                    else:
                        q_minus = copies[i].qpos[qadr] + h["a"] * (period**2 / 2)
                        qd_minus = copies[i].qvel[dadr] + h["a"] * period
                        r = q_meas[b] - q_minus
                        h["q"], h["qd"], h["a"] = q_minus + gains[0] * r, qd_minus + gains[1] * r, h["a"] + gains[2] * r
                    rate[b] = h["qd"]
            commands[k, rows] = runs[rows[0]].controller.step(t, q_meas, rate)
            for b, i in enumerate(rows):
                out[i]["q_meas"][k] = q_meas[b]
                if rate is not None:
                    out[i]["qd_est"][k] = rate[b]
        for i, (run, plant) in enumerate(zip(runs, plants)):
            tau_d = _disturbance(run, n_joints, t)
            while pending[i] and pending[i][0].time <= t + 1e-12:
                robot.set_payload_mass(models[i], pending[i].pop(0).mass)
            applied = commands[k - settings.delay_ticks, i] if k >= settings.delay_ticks else np.zeros(n_joints)
            tau = np.clip(applied, -limit, limit)
            plant.ctrl[act] = tau / gear
            plant.qfrc_applied[dadr] = tau_d
            record = out[i]
            record["q"][k], record["qd"][k] = plant.qpos[qadr], plant.qvel[dadr]
            record["tau_cmd"][k], record["tau"][k], record["tau_d"][k] = commands[k, i], tau, tau_d
            if i in copies:
                observer = copies[i]
                observer.qpos[qadr], observer.qvel[dadr], observer.ctrl[:] = hat[i]["q"], hat[i]["qd"], plant.ctrl
        for i, plant in enumerate(plants):
            for _ in range(substeps):
                mujoco.mj_step(models[i], plant)
                if i in copies:
                    mujoco.mj_step(observers[i], copies[i])
    return out
