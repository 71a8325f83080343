"""simulate against the loop written out run by run (tests/oracles/loop.py): bit for bit, on every
shipped controller type and rate estimator, with encoder noise, delay, disturbances and a payload change
(which the model-based controllers' models, the plant's as it starts or another robot scaled, do not see)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from oracles.loop import closed_loop

from mrrsim.config import load_experiment
from mrrsim.experiment.suite import plan
from mrrsim.resources import configs_dir
from mrrsim.sim import simulate

CONTROLLERS = [
    {"name": "PD", "type": "pd"},
    {"name": "T1 fixed", "type": "fuzzy_fixed", "sets": "t1"},
    {"name": "T1 varying", "type": "fuzzy_varying", "sets": "t1", "lambda": [0.5, 0.4]},
    {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"},
    {"name": "IT2 fixed, KM", "type": "fuzzy_fixed", "sets": "it2", "engine": "km"},
    {
        "name": "IT2 varying",
        "type": "fuzzy_varying",
        "sets": "it2",
        "lambda": [1.0, 1.9],
        "robust": [{"kind": "sigma", "sigma": 0.03}, {"kind": "dead_zone"}],
    },
    {"name": "IT2 varying + u_e", "type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9], "compensator": {}},
    {"name": "user", "type": "custom", "path": "custom_laws:Scaled", "params": {"gain": 300.0}},
    {"name": "PID", "type": "pid", "ki": 500.0, "integral_limit": 5.0},
    {"name": "PD+FG", "type": "pd_friction", "gravity": True, "model": {"scale": {"friction": 0.8}}},
    {"name": "CT", "type": "computed_torque", "bandwidth_hz": 3.0, "friction_velocity": "estimate"},
    {"name": "SMC", "type": "sliding_mode", "slope": 5.0, "switching_gain": 50.0, "boundary_layer_deg_s": 5.0,
     "uses_model": True, "model": {"robot": "perpendicular", "scale": {"mass": 1.2}}},
]  # fmt: skip
DISTURBANCES = [
    {"kind": "step", "joint": 1, "magnitude": 5.0, "start": 0.3},
    {"kind": "sine", "joint": 2, "magnitude": 2.0, "frequency_hz": 1.0},
    {"kind": "noise", "joint": 1, "magnitude": 1.0},
]


@pytest.mark.parametrize(
    "rate, delay",
    [
        ({"kind": "observer", "disturbance": "acceleration", "process_std": 3.0}, 1),
        ({"kind": "lowpass", "cutoff_hz": 10.0}, 2),
    ],
)
def test_the_loop_equals_the_loop_written_out_run_by_run(rate, delay):
    overrides = [
        "sim.duration=1.0",
        "sensor.noise_std_deg=0.05",
        f"sensor.rate={json.dumps(rate)}",
        f"sim.delay_ticks={delay}",
        f"disturbances={json.dumps(DISTURBANCES)}",
        'payload_changes=[{"time": 0.5, "mass": 4.0}]',
        f"controllers={json.dumps(CONTROLLERS)}",
    ]
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", overrides)
    (batch,) = plan(config)[1]
    traces = simulate(batch.models, batch.runs, config.sim)
    (fresh,) = plan(config)[1]  # the same runs built again: fresh controllers and generators
    expected = closed_loop(fresh.models, fresh.runs, config.sim)
    observed = rate["kind"] == "observer"
    assert len(traces) == 2 * len(CONTROLLERS)
    for trace, oracle in zip(traces, expected):
        assert trace.failure is None and len(trace) == config.sim.n_ticks
        for key in ("q", "qd", "q_meas", "tau_cmd", "tau", "tau_d"):
            np.testing.assert_array_equal(getattr(trace, key), oracle[key], err_msg=key)
        if observed:
            np.testing.assert_array_equal(trace.controller["qd_est"], oracle["qd_est"])
    assert np.ptp(expected[0]["tau_d"][:, 0]) > 1.0  # the disturbances and the noise acted
    assert not np.array_equal(
        expected[0]["q_meas"], np.round(expected[0]["q_meas"] / (2 * np.pi / 409600)) * (2 * np.pi / 409600)
    )


def test_an_observed_run_that_diverges_stops_alone_and_leaves_the_others_bit_for_bit():
    """A run stopped by the health checks leaves the Batch's other simulations (the other runs
    and every observer copy, which go on stepping) exactly as they are without it."""
    base = ["sim.duration=3.0", "robots=[parallel]", "sensor.noise_std_deg=0.05"]
    kept = CONTROLLERS[:2]
    unstable = {"name": "unstable", "type": "custom", "path": "custom_laws:Unstable"}
    with_it, without = (
        load_experiment(configs_dir() / "paper_handtuned.yaml", [*base, f"controllers={json.dumps(c)}", "baseline=PD"])
        for c in (kept + [unstable], kept)
    )
    (batch,) = plan(with_it)[1]
    assert all(run.observer_gains is not None for run in batch.runs)
    traces = simulate(batch.models, batch.runs, with_it.sim)
    (alone,) = plan(without)[1]
    expected = simulate(alone.models, alone.runs, without.sim)
    assert traces[2].failure is not None and "exceeds" in traces[2].failure and len(traces[2]) < 300
    for trace, reference in zip(traces[:2], expected):
        assert trace.failure is None and len(trace) == 300
        for key in ("q", "qd", "q_meas", "tau"):
            np.testing.assert_array_equal(getattr(trace, key), getattr(reference, key), err_msg=key)
        np.testing.assert_array_equal(trace.controller["qd_est"], reference.controller["qd_est"])
