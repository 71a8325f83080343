"""Durations past their documented caps are refused naming the key, in every command's config;
the UUB's reference peaks are sampled in chunks of bounded memory."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.config import ConfigError, load_experiment, read_with_overrides, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.control import PointToPoint, sine
from mrrsim.experiment.uub import reference_peaks
from mrrsim.resources import configs_dir


@pytest.mark.parametrize("duration", ["1e308", "1e7", "inf"])
def test_a_duration_past_the_cap_is_refused_naming_the_key(duration):
    with pytest.raises(ConfigError, match=r"sim\.duration"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", [f"sim.duration={duration}"])


def test_the_cap_counts_physics_steps():
    assert load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=1e6"]).sim.duration == 1e6  # 10⁹ steps
    with pytest.raises(ConfigError, match="physics steps"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=1e6", "sim.physics_dt=0.0005"])


@pytest.mark.parametrize(
    ("case", "schema", "key", "value"),
    [
        ("case_a", SisoStabilityCase, "steps", 10**7),
        ("case_b", PendulumCase, "duration", 1e9),
        ("case_c", TsCase, "duration", 1e7),
        ("case_d", TsCase, "duration", 1e4),
    ],
)
def test_a_stability_case_horizon_past_its_cap_is_refused(case, schema, key, value):
    data, source = read_with_overrides(configs_dir() / "stability" / f"{case}.yaml", [f"{key}={value}"])
    with pytest.raises(ConfigError, match=key):
        validate(data, schema, source)
    validate(read_with_overrides(configs_dir() / "stability" / f"{case}.yaml")[0], schema, source)  # as shipped: fine


@pytest.mark.parametrize("ref", [sine(np.pi / 2, 0.05, 2), PointToPoint(np.zeros(2), np.array([1.0, -0.5]), 1.3, 0.2)])
@pytest.mark.parametrize("chunk", [1, 7, 65536])
def test_reference_peaks_in_chunks_equal_sampling_every_tick(ref, chunk):
    """The peaks of q̇_d and q̈_d, sampled in chunks, against a loop over every sample."""
    duration, dt = 3.0, 0.01
    t = np.arange(0.0, duration + dt, dt)
    rates = np.array([ref(x)[1] for x in t])
    accelerations = np.gradient(rates, dt, axis=0)
    expected = np.linalg.norm(rates, axis=1).max(), np.linalg.norm(accelerations, axis=1).max()
    np.testing.assert_allclose(reference_peaks(ref, duration, dt, chunk), expected, rtol=1e-12)


def test_a_rate_filter_at_or_above_nyquist_is_refused():
    with pytest.raises(ConfigError, match=r"sensor.rate.cutoff_hz = 50 Hz is not below .* Nyquist"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate={kind: lowpass, cutoff_hz: 50}"])
