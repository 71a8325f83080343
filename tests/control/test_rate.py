"""The rate estimators (mrrsim.control.rate) as the controller's kernel runs them: one step by hand,
the steady-state Kalman gains against Kalata's closed form and an iterated Riccati recursion, and
the lag on a ramp of rate and on sines against closed forms. Their noise gain against a Monte Carlo
run is in test_robust.py (noise_band); each estimator's contract in test_contracts.py."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from mrrsim.config import ConfigError, load_experiment
from mrrsim.control import PD, TrackingController, sine
from mrrsim.control.rate import KalmanRate, difference, kalman, lowpass, validate_rate
from mrrsim.resources import configs_dir

T = 0.01


def _estimates(rate, angles, initial_rate=0.0):
    """The kernel's q̇̂ per tick for one joint's angles from t = 0, reset on a sine reference whose
    rate at t = 0 (what the controller assumes at its first tick) is ``initial_rate``."""
    reference = sine(initial_rate / (2 * np.pi * 0.05), 0.05, 1)
    controller = TrackingController(PD(0.0, 0.0), reference, T, rate)
    controller.reset(np.array([angles[0]]))
    out = []
    for k, q in enumerate(angles):
        controller.step(k * T, np.array([q]))
        out.append(controller.last["qd_est"][0, 0])
    return np.array(out)


def _kalata(measurement_std: float, accel_std: float) -> tuple[float, float]:
    """α and β of the steady-state α–β filter from the tracking index λ = σ_w·T²/σ_v (Kalata 1984)."""
    lam = accel_std * T**2 / measurement_std
    r = (4 + lam - math.sqrt(8 * lam + lam**2)) / 4
    alpha = 1 - r**2
    return alpha, 2 * (2 - alpha) - 4 * math.sqrt(1 - alpha)


def test_one_step_of_each_estimator_by_hand():
    """From q₀ = 0.2 at an assumed 0.5 rad/s, q₁ = 0.21 (T = 10 ms): the difference reads
    0.01/T = 1; the 10 Hz low-pass 0.5 + α(1 − 0.5); the α–β filter at λ = 1 (α = 3/4, β = 1/2)
    predicts 0.205, sees an innovation of 0.005 and reads 0.5 + (β/T)·0.005 = 0.75."""
    angles = [0.2, 0.21]
    assert _estimates(difference(T), angles, 0.5)[1] == pytest.approx(1.0, rel=1e-12)
    alpha = 1 - math.exp(-2 * math.pi * 10 * T)
    assert _estimates(lowpass(T, 10.0), angles, 0.5)[1] == pytest.approx(0.5 + alpha * 0.5, rel=1e-12)
    assert _kalata(1e-4, 1.0) == pytest.approx((0.75, 0.5))
    estimates = _estimates(kalman(T, 1e-4, 1.0, 2), angles, 0.5)
    assert estimates[0] == 0.5 and estimates[1] == pytest.approx(0.75, rel=1e-9)


@pytest.mark.parametrize("order", [2, 3])
@pytest.mark.parametrize("measurement_std, process_std", [(1e-4, 1.0), (1e-5, 30.0), (2e-3, 0.5)])
def test_the_kalman_gain_is_the_riccati_recursions_limit(order, measurement_std, process_std):
    """The steady-state gain (scipy's discrete Riccati solver) against the plain Kalman recursion
    run from P = I for 5000 ticks; for the α–β filter also against Kalata's α and β."""
    rate = kalman(T, measurement_std, process_std, order)
    f = np.array([[T ** (j - i) / math.factorial(j - i) if j >= i else 0.0 for j in range(order)] for i in range(order)])
    g = np.array([T ** (order - i) / math.factorial(order - i) for i in range(order)])
    q, p = process_std**2 * np.outer(g, g), np.eye(order)
    for _ in range(5000):
        p = f @ p @ f.T + q
        gain = p[:, 0] / (p[0, 0] + measurement_std**2)
        p = p - np.outer(gain, p[0])
    np.testing.assert_allclose(rate.b[:order], gain, rtol=1e-7)
    if order == 2:
        alpha, beta = _kalata(measurement_std, process_std)
        np.testing.assert_allclose(rate.b[:2], [alpha, beta / T], rtol=1e-9)


def _lowpass_lag(cutoff: float) -> float:
    """The low-pass's lag on a ramp of rate, by hand: the difference's T/2 plus the geometric
    filter's mean delay (1 − α)/α ticks."""
    alpha = 1 - math.exp(-2 * math.pi * cutoff * T)
    return T / 2 + T * (1 - alpha) / alpha


def _alpha_beta_lag(measurement_std: float, accel_std: float) -> float:
    """The α–β filter's rate bias under constant acceleration a is a·T·(2α − β)/(2β) (Bar-Shalom
    et al. 2001, §6.5): a lag of T·(2α − β)/(2β)."""
    alpha, beta = _kalata(measurement_std, accel_std)
    return T * (2 * alpha - beta) / (2 * beta)


RAMP_CASES = {
    "difference": (difference(T), T / 2),
    "lowpass 10 Hz": (lowpass(T, 10.0), _lowpass_lag(10.0)),
    "lowpass 3 Hz": (lowpass(T, 3.0), _lowpass_lag(3.0)),
    "alpha-beta": (kalman(T, 1e-4, 1.0, 2), _alpha_beta_lag(1e-4, 1.0)),
    "alpha-beta slow": (kalman(T, 1e-3, 0.2, 2), _alpha_beta_lag(1e-3, 0.2)),
    "alpha-beta-gamma": (kalman(T, 1e-4, 10.0, 3), 0.0),
}


@pytest.mark.parametrize("name", list(RAMP_CASES))
def test_the_lag_on_a_ramp_of_rate_matches_the_closed_form(name):
    """q = c·t²/2 (c = 2 rad/s²) for 30 s through the kernel: q̇̂ − c·t settles at −c·τ, τ by hand
    (difference, low-pass, α–β) or 0 (α–β–γ, which follows constant acceleration), and equal to
    :meth:`ramp_lag`."""
    rate, lag = RAMP_CASES[name]
    c, t = 2.0, np.arange(3000) * T
    error = _estimates(rate, c * t**2 / 2) - c * t
    assert error[-1] == pytest.approx(-c * lag, abs=1e-7)
    assert rate.ramp_lag() == pytest.approx(lag, abs=1e-12)


@pytest.mark.parametrize("name", list(RAMP_CASES))
@pytest.mark.parametrize("frequency", [0.05, 0.5])
def test_the_lag_on_a_sine_matches_the_frequency_response(name, frequency):
    """q = sin(2πft) through the kernel for 40 s (past the start), the estimate fitted by least
    squares as a·sin + b·cos: its phase behind the true rate 2πf·cos(2πft), over 2πf, is
    :meth:`delay`; the difference's is T/2 exactly (its H(e^{jωT})/(jω) = e^{−jωT/2}·sinc)."""
    rate, _ = RAMP_CASES[name]
    omega, t = 2 * np.pi * frequency, np.arange(4000) * T
    estimate = _estimates(rate, np.sin(omega * t))[2000:]
    basis = np.column_stack([np.cos(omega * t[2000:]), np.sin(omega * t[2000:])])
    (cos_part, sin_part), *_ = np.linalg.lstsq(basis, estimate, rcond=None)
    delay = math.atan2(sin_part, cos_part) / omega  # estimate ∝ cos(ω(t − delay))
    assert delay == pytest.approx(rate.delay(frequency), abs=1e-6)
    if name == "difference":
        assert delay == pytest.approx(T / 2, abs=1e-9)


def test_a_bad_rate_entry_names_its_key():
    with pytest.raises(ValueError, match=r"unknown rate estimator 'kalmann' \(did you mean 'kalman'\?\)"):
        validate_rate({"kind": "kalmann"})
    with pytest.raises(ValidationError, match="process_std"):
        KalmanRate.model_validate({"kind": "kalman"})
    with pytest.raises(ConfigError, match=r"sensor.rate.*cutoff_hz.*greater than 0"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate={kind: lowpass, cutoff_hz: -1}"])
    with pytest.raises(ConfigError, match=r"sensor.rate.disturbance: .*'none' or 'acceleration'"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate.disturbance=torque"])
    with pytest.raises(ConfigError, match=r"sensor.rate.process_std: .*greater than 0"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate.process_std=0"])
    with pytest.raises(ConfigError, match=r"rate_filter_hz is replaced by sensor.rate: write rate: \{kind: lowpass"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate_filter_hz=5"])
