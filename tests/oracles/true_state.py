"""A closed loop on the true state, for the baselines' closed forms: an MjData plant, a
TrackingController handed the plant's exact angles and rates each tick (the ``passthrough``
estimator), no encoder, noise or delay, the command held over the control period.

The model terms come from mrrsim's own supplier (mrrsim.sim.model_terms), the thing under test,
on the model the caller names; the plant is stepped with MuJoCo alone.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from mrrsim.control import ControllerRow, TrackingController, controller_type, validate_controller
from mrrsim.control.rate import passthrough
from mrrsim.control.schema import TuningConfig
from mrrsim.robot import RobotReadout
from mrrsim.sim.model_terms import ModelTerms

TUNING = TuningConfig(kp=0.0, kd=0.0, fuzzy_gain=0.0, e_range_deg=1.0, e_dot_range_deg_s=1.0)


def without_friction(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of ``model`` with no Coulomb friction and no damping on any joint."""
    out = copy.copy(model)
    out.dof_frictionloss[:] = 0.0
    out.dof_damping[:] = 0.0
    return out


def law_of(entry: dict, kp=0.0, kd=0.0):
    """The law of one controller entry with the tuning block's Kp and Kd given."""
    cfg = validate_controller({"name": "c", **entry})
    tuning = TUNING.model_copy(update={"kp": kp, "kd": kd})
    return controller_type(cfg.type).build([ControllerRow(cfg, tuning)], 2)


def true_state_loop(plant, law, reference, period, duration, q0, qd0, control_model=None, disturbance=None):
    """Run ``law`` on ``plant`` from (q0, q̇0) for ``duration`` s; per tick t, q, q̇ (ticks, J), τ and
    the law's parts (copied). ``control_model`` is the controller's model (default: the plant);
    ``disturbance`` (J,) N·m acts on the joints throughout."""
    readout = RobotReadout.from_model(plant)
    qadr, dadr, act = (np.asarray(a) for a in (readout.qpos_adr, readout.dof_adr, readout.actuator_ids))
    gear = np.asarray(readout.gear, dtype=float)
    data = mujoco.MjData(plant)
    data.qpos[qadr], data.qvel[dadr] = q0, qd0
    mujoco.mj_forward(plant, data)
    controller = TrackingController(law, reference, period, passthrough(period))
    controller.reset(data.qpos[qadr].copy())
    if controller.model_terms:
        runner = controller.runner
        model = plant if control_model is None else control_model
        controller.supply(ModelTerms([model], runner.model_rows, runner.terms, runner.needs))
    substeps = int(round(period / plant.opt.timestep))
    out = {"t": [], "q": [], "qd": [], "tau": [], "parts": []}
    for k in range(int(round(duration / period))):
        t = k * period
        q, qd = data.qpos[qadr].copy(), data.qvel[dadr].copy()
        tau = controller.step(t, q, rate=qd[None])
        for key, value in (("t", t), ("q", q), ("qd", qd), ("tau", tau)):
            out[key].append(value)
        out["parts"].append({key: np.array(value[0]) for key, value in controller.parts.items()})
        data.ctrl[act] = tau / gear
        if disturbance is not None:
            data.qfrc_applied[dadr] = disturbance
        for _ in range(substeps):
            mujoco.mj_step(plant, data)
    return {key: (value if key == "parts" else np.array(value)) for key, value in out.items()}
