"""The model-based rate observer (mrrsim.sim.observer) in the loop and replayed on its own.

A replay feeds a fresh observer only what a controller has, the measured angles and the applied
torques of a run, on a model built afresh: that it reproduces the loop's estimates exactly shows
the loop's observer reads nothing of the plant's state (neither its qvel nor anything derived from
it). On a run with the encoder's quantisation and no noise, its RMS error against the simulator's
true q̇ is at most half the backward difference's; its noise is its correction's, which sizes the
dead zone; under model mismatch it stays bounded, its disturbance state keeps its error below
the filters', and the errors are printed beside theirs.
"""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from mujoco.batch import Batch

from mrrsim.config import load_experiment
from mrrsim.control.rate import validate_rate
from mrrsim.experiment import run_suite
from mrrsim.experiment.suite import plan
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout
from mrrsim.sim.observer import RateObserver

OBSERVER = {"kind": "observer", "disturbance": "acceleration", "process_std": 3.0}  # configs/paper_handtuned.yaml's
WITHOUT_DISTURBANCE = {"kind": "observer", "process_std": 0.03}


def _suite(rate: dict, *extra: str, duration: float = 6.0):
    """The paper suite on the parallel robot with estimator ``rate``."""
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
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


def _replay(model: mujoco.MjModel, config, trace, rate: dict | None = None) -> np.ndarray:
    """A fresh observer on ``model`` (with the gains of ``rate``, else the run's), in a Batch of its
    own, fed the run's measured angles and applied torques alone."""
    robot = RobotReadout.from_model(model)
    rate = config.sensor.rate if rate is None else validate_rate(rate)
    gains = np.array([rate.gains(config.sim.control_period, config.sensor.measurement_std())])
    model.opt.timestep = config.sim.physics_dt
    batch = Batch(model, 1)
    qpos, qvel, ctrl = (batch.bind(f) for f in ("qpos", "qvel", "ctrl"))
    period = config.sim.control_period
    observer = RateObserver(np.array([0]), 1, gains, period, qpos, qvel, ctrl, robot.qpos_adr, robot.dof_adr)
    own = observer.own([0])
    observer.start(own, trace.qd_d[:1])
    command = np.zeros((1, model.nu))
    out = []
    for k in range(len(trace)):
        out.append(observer.correct(own, trace.q_meas[k : k + 1])[0].copy())
        command[0, robot.actuator_ids] = trace.tau[k] / np.asarray(robot.gear)
        observer.predict(command)
        batch.step(nstep=config.sim.substeps)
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


def test_the_observers_rate_noise_is_its_corrections_which_sizes_the_dead_zone():
    """With the plant's own model, at 0.1° of encoder noise, the PD runs' rate error per joint is
    the noise through the correction's α–β–γ filter (its closed-form noise gain, which
    ``noise_band`` sizes the dead zone with) within 10 %."""
    config, results = _suite(OBSERVER, "sensor.noise_std_deg=0.1", duration=20.0)
    correction = config.sensor.rate.correction(config.sim.control_period, config.sensor.measurement_std())
    expected = config.sensor.measurement_std() * np.sqrt(correction.noise_gain())
    (pd,) = [r for r in results if r.controller == "PD"]
    after = pd.trace.t >= 1.0
    error = np.std(pd.trace.controller["qd_est"][after] - pd.trace.qd[after], axis=0)
    np.testing.assert_allclose(error, expected, rtol=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("friction", [0.7, 1.3])
def test_under_model_mismatch_the_observer_stays_bounded_and_errs_less_than_the_filters(friction, capsys):
    """The plant carries 10 kg from t = 0 where the observer's model has the payload's 6.8 kg, and
    the model's joint friction and damping are ×0.7 or ×1.3 the plant's: a replay of the run on
    that model, at 0.01° of noise, over one period of the reference (20 s). The observer's
    estimate stays finite, its RMS error not growing (over the period's second half, the mirror
    image of the first, within 1.5× the first half's after its first second) and below the difference's and the 10 Hz low-pass's
    on the same run (theirs is the sensor's error, not a model's); without its disturbance state
    the unmodelled force shows as a rate bias, and its error is larger. All are printed."""
    change = "payload_changes=[{time: 0.0, mass: 10.0}]"
    noise = "sensor.noise_std_deg=0.01"
    config, results = _suite(OBSERVER, change, noise, duration=20.0)
    model = _model(config)
    model.dof_frictionloss[:] *= friction
    model.dof_damping[:] *= friction
    filters = {
        name: {r.controller: _rms_rate_error(r.trace) for r in _suite(rate, change, noise, duration=20.0)[1]}
        for name, rate in (("difference", {"kind": "difference"}), ("lowpass", {"kind": "lowpass", "cutoff_hz": 10.0}))
    }
    for result in results:
        trace = result.trace
        after, first, second = trace.t >= 1.0, (trace.t >= 1.0) & (trace.t < 10.0), trace.t >= 10.0
        errors = {}
        for name, rate in (("observer", None), ("without disturbance", WITHOUT_DISTURBANCE)):
            replayed = _replay(model, config, trace, rate)
            assert np.isfinite(replayed).all()
            errors[name] = float(np.sqrt(np.mean((replayed[after] - trace.qd[after]) ** 2)))
            early, late = (float(np.sqrt(np.mean((replayed[h] - trace.qd[h]) ** 2))) for h in (first, second))
            assert late <= 1.5 * early, (name, early, late)
        errors |= {name: errors_of[result.controller] for name, errors_of in filters.items()}
        with capsys.disabled():
            print(
                f"\n10 kg plant, 6.8 kg model, friction ×{friction}: {result.controller}: RMS rate error (deg/s) "
                + ", ".join(f"{name} {np.degrees(error):.3f}" for name, error in errors.items())
            )
        assert errors["observer"] < min(errors["difference"], errors["lowpass"], errors["without disturbance"]), errors
