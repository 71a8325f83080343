"""The model-based rate observer (mrrsim.sim.observer) in the loop and replayed on its own.

A replay feeds a fresh observer only what a controller has, the measured angles and the applied
torques of a run, on a model built afresh: that it reproduces the loop's estimates exactly shows
the loop's observer reads nothing of the plant's state (neither its qvel nor anything derived from
it). On a run with the encoder's quantisation and no noise, its RMS error against the simulator's
true q̇ is at most half the backward difference's; under model mismatch it stays bounded, and the
errors are printed beside the filters'.
"""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from mrrsim.config import load_experiment
from mrrsim.control.rate import ObserverRate
from mrrsim.experiment import run_suite
from mrrsim.experiment.suite import plan
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout
from mrrsim.sim.observer import RateObserver

OBSERVER = {"kind": "observer", "process_std": 0.03}


def _suite(rate: dict, *extra: str, duration: float = 6.0):
    """The paper suite on the parallel robot with estimator ``rate``."""
    config = load_experiment(
        configs_dir() / "paper.yaml",
        [
            f"sim.duration={duration}",
            "robots=[parallel]",
            f"sensor.rate={json.dumps(rate)}",
            *extra,
        ],
    )
    return config, run_suite(config, progress=False)


def _rms_rate_error(trace) -> float:
    """RMS of q̇̂ − q̇ after the first second, rad/s, over both joints."""
    after = trace.t >= 1.0
    return float(np.sqrt(np.mean((trace.controller["qd_est"][after] - trace.qd[after]) ** 2)))


def _replay(model: mujoco.MjModel, config, trace) -> np.ndarray:
    """A fresh observer on ``model`` fed the run's measured angles and applied torques alone."""
    robot = RobotReadout.from_model(model)
    rate = config.sensor.rate
    gains = np.array([rate.gains(config.sim.control_period, config.sensor.measurement_std())])
    model.opt.timestep = config.sim.physics_dt
    observer = RateObserver(np.array([0]), 1, [model], gains, config.sim.substeps, robot.qpos_adr, robot.dof_adr)
    observer.start([0], trace.qd_d[:1])
    ctrl = np.zeros((1, model.nu))
    out = []
    for k in range(len(trace)):
        out.append(observer.correct([0], trace.q_meas[k : k + 1])[0].copy())
        ctrl[0, robot.actuator_ids] = trace.tau[k] / np.asarray(robot.gear)
        observer.predict(ctrl)
    return np.array(out)


def _model(config):
    _, batches = plan(config)
    return batches[0].models[0]


def test_a_fresh_observer_fed_only_angles_and_torques_reproduces_the_loops_estimates():
    config, results = _suite(OBSERVER, "sensor.noise_std_deg=0.1")
    for result in results:
        replayed = _replay(_model(config), config, result.trace)
        np.testing.assert_allclose(replayed, result.trace.controller["qd_est"], rtol=0, atol=1e-12)


def test_on_a_quantised_run_the_observer_errs_at_most_half_as_much_as_the_difference():
    observed = {r.controller: _rms_rate_error(r.trace) for r in _suite(OBSERVER)[1]}
    differenced = {r.controller: _rms_rate_error(r.trace) for r in _suite({"kind": "difference"})[1]}
    for controller, error in observed.items():
        assert error <= 0.5 * differenced[controller], (controller, error, differenced[controller])


@pytest.mark.parametrize("friction", [0.7, 1.3])
def test_under_model_mismatch_the_observer_stays_bounded(friction, capsys):
    """The plant carries 10 kg from t = 0 where the observer's model has the payload's 6.8 kg, and
    the model's joint friction and damping are ×0.7 or ×1.3 the plant's: a replay of the run on
    that model. The observer's estimate stays finite, its RMS error under 0.1 rad/s and not growing
    (the last second's within 1.5× the run's); it is printed beside the difference's and the 10 Hz
    low-pass's on the same run (theirs is the sensor's error, not a model's)."""
    change = "payload_changes=[{time: 0.0, mass: 10.0}]"
    config, results = _suite(OBSERVER, change, "sensor.noise_std_deg=0.01")
    model = _model(config)
    model.dof_frictionloss[:] *= friction
    model.dof_damping[:] *= friction
    filters = {
        name: {r.controller: _rms_rate_error(r.trace) for r in _suite(rate, change, "sensor.noise_std_deg=0.01")[1]}
        for name, rate in (("difference", {"kind": "difference"}), ("lowpass", {"kind": "lowpass", "cutoff_hz": 10.0}))
    }
    for result in results:
        trace = result.trace
        replayed = _replay(model, config, trace)
        after = trace.t >= 1.0
        error = float(np.sqrt(np.mean((replayed[after] - trace.qd[after]) ** 2)))
        last = trace.t >= trace.t[-1] - 1.0
        late = float(np.sqrt(np.mean((replayed[last] - trace.qd[last]) ** 2)))
        assert np.isfinite(replayed).all() and error < 0.1 and late <= 1.5 * error, (error, late)
        with capsys.disabled():
            print(
                f"\n10 kg plant, 6.8 kg model, friction ×{friction}: {result.controller}: RMS rate error "
                f"observer {np.degrees(error):.3f}, lowpass {np.degrees(filters['lowpass'][result.controller]):.3f}, "
                f"difference {np.degrees(filters['difference'][result.controller]):.3f} deg/s"
            )
