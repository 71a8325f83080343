"""The robust modifications of the gradient law against one-step updates worked by hand, and the
noise band against a Monte Carlo run of the rate estimate it models (the controller kernel's)."""

import math

import numpy as np
import pytest

from mrrsim.config import ConfigError, load_experiment
from mrrsim.control import PD, TrackingController, sine
from mrrsim.control.fuzzy_pd import FuzzyPD
from mrrsim.control.rate import difference, kalman, lowpass
from mrrsim.control.robust import noise_band
from mrrsim.experiment.build import control_law, runs
from mrrsim.fuzzy import macvicar_whelan_rule_base
from mrrsim.resources import configs_dir

DT, F, LAM = 0.01, 10.0, 1.0


def _law(**robust) -> FuzzyPD:
    """T1 sets, TSK5 with m + n = 1, unit ranges, no PD: at e = 0.5, ė = 0 only rules 5 (ZE, ZE)
    and 8 (PB, ZE) fire, 0.5 each, so by hand φ⁵ = φ⁸ = 0.5, X has 0.25 at entries 4 and 7 (the
    e_n half) and zeros elsewhere, and r = ė_n + Λe_n = 0.5."""
    law = FuzzyPD(
        [macvicar_whelan_rule_base("t1")],
        "tsk5",
        kp=0.0,
        kd=0.0,
        gain=1.0,
        e_scale=1.0,
        e_dot_scale=1.0,
        params={"m": 0.45, "n": 0.55},
        lam=LAM,
        adaptation="gradient",
        f=F,
        **robust,
    )
    law.reset(1, 1)
    return law


X_BY_HAND = np.zeros(18)
X_BY_HAND[[4, 7]] = 0.25
R_BY_HAND = 0.5
E, E_DOT = np.array([[0.5]]), np.array([[0.0]])


def _step(law: FuzzyPD, theta: np.ndarray) -> np.ndarray:
    law.theta[:] = theta
    law(E, E_DOT, DT)
    return law.theta[0, 0]


def test_plain_gradient_step_by_hand():
    law = _law()
    theta0 = law.theta0[0]
    np.testing.assert_allclose(_step(law, theta0), theta0 + DT / F * X_BY_HAND * R_BY_HAND, rtol=0, atol=1e-15)


def test_sigma_modification_step_by_hand():
    law = _law(sigma=2.0)
    theta0, drift = law.theta0[0], np.linspace(-1.0, 1.0, 18)
    expected = theta0 + drift + DT / F * (X_BY_HAND * R_BY_HAND - 2.0 * drift)
    np.testing.assert_allclose(_step(law, theta0 + drift), expected, rtol=0, atol=1e-14)


def test_e_modification_step_by_hand():
    law = _law(nu=3.0)
    theta0, drift = law.theta0[0], np.linspace(-1.0, 1.0, 18)
    expected = theta0 + drift + DT / F * (X_BY_HAND * R_BY_HAND - 3.0 * abs(R_BY_HAND) * drift)
    np.testing.assert_allclose(_step(law, theta0 + drift), expected, rtol=0, atol=1e-14)


def test_dead_zone_step_by_hand():
    theta0 = _law().theta0[0]
    moved = _step(_law(dead_zone=0.2), theta0)  # r_δ = 0.5 - 0.2
    np.testing.assert_allclose(moved, theta0 + DT / F * X_BY_HAND * 0.3, rtol=0, atol=1e-15)
    assert np.array_equal(_step(_law(dead_zone=0.6), theta0), theta0)  # |r| inside the zone: no adaptation


def test_projection_step_by_hand_and_keeps_theta_in_its_ball():
    law = _law(radius=0.5)
    theta0 = law.theta0[0]
    start = theta0 + 0.5 * np.eye(18)[4]  # on the boundary; the step pushes entry 4 further out
    unprojected = start + DT / F * X_BY_HAND * R_BY_HAND
    drift = unprojected - theta0
    np.testing.assert_allclose(_step(law, start), theta0 + 0.5 * drift / np.linalg.norm(drift), rtol=0, atol=1e-15)
    rng = np.random.default_rng(0)
    for _ in range(200):  # any inputs, any start inside the ball: Θ never leaves it
        law.theta[:] = theta0 + rng.uniform(-0.1, 0.1, 18)
        for _ in range(20):
            law(rng.uniform(-3, 3, (1, 1)), rng.uniform(-3, 3, (1, 1)), 1.0)
            assert np.linalg.norm(law.theta[0, 0] - theta0) <= 0.5 + 1e-12


def test_sigma_modification_decays_theta_without_excitation_at_its_rate():
    law = _law(sigma=4.0)
    theta0, drift = law.theta0[0], np.linspace(-1.0, 1.0, 18)
    law.theta[:] = theta0 + drift
    ticks = 500
    for _ in range(ticks):  # e = ė = 0: X = 0, nothing excites Θ
        law(np.zeros((1, 1)), np.zeros((1, 1)), DT)
    factor = (1 - DT * 4.0 / F) ** ticks  # ≈ exp(−σt/f), t = 5 s
    np.testing.assert_allclose(law.theta[0, 0] - theta0, drift * factor, rtol=1e-10, atol=1e-15)
    assert factor == pytest.approx(math.exp(-4.0 * ticks * DT / F), rel=0.02)


def test_robust_modifications_are_refused_for_the_algebraic_law():
    with pytest.raises(ValueError, match="gradient law, not the algebraic"):
        FuzzyPD(
            [macvicar_whelan_rule_base("t1")],
            "tsk5",
            0.0,
            0.0,
            1.0,
            1.0,
            1.0,
            {"m": 0.5, "n": 0.5},
            adaptation="algebraic",
            sigma=1.0,
        )


PERIOD_MC, NOISE_MC, RESOLUTION_MC = 0.01, 1e-3, 2e-3
ESTIMATORS = {
    "difference": difference(PERIOD_MC),
    "lowpass 10 Hz": lowpass(PERIOD_MC, 10.0),
    "kalman cv": kalman(PERIOD_MC, math.hypot(NOISE_MC, RESOLUTION_MC / math.sqrt(12)), 1.0, 2),
    "kalman ca": kalman(PERIOD_MC, math.hypot(NOISE_MC, RESOLUTION_MC / math.sqrt(12)), 10.0, 3),
}


@pytest.mark.parametrize("name", list(ESTIMATORS))
def test_noise_band_matches_a_monte_carlo_run_of_the_rate_estimator(name):
    """Each estimator's steady-state noise (its closed form, ``noise_band`` and ``noise_gain``)
    against 200 000 ticks of white angle error through the controller's kernel, within 1 %."""
    rate = ESTIMATORS[name]
    e_scale, e_dot_scale, lam = 0.05, 0.2, 0.7
    rng = np.random.default_rng(1)
    n = 200_000
    q = NOISE_MC * rng.standard_normal(n) + rng.uniform(-RESOLUTION_MC / 2, RESOLUTION_MC / 2, n)  # the angle error
    controller = TrackingController(PD(0.0, 0.0), sine(0.0, 0.05, 1), PERIOD_MC, rate)  # its kernel's estimate
    controller.reset(q[:1, None])
    q_dot = np.empty(n)
    for k in range(n):
        controller.step(k * PERIOD_MC, q[k : k + 1, None])
        q_dot[k] = controller.last["qd_est"][0, 0]
    r = (-q_dot / e_dot_scale - lam * q / e_scale)[1000:]  # e = −q, past the filter's start
    expected = noise_band(NOISE_MC, RESOLUTION_MC, rate, e_scale, e_dot_scale, lam)
    assert np.std(r) == pytest.approx(expected, rel=0.01)
    variance = NOISE_MC**2 + RESOLUTION_MC**2 / 12
    assert np.std(q_dot[1000:]) == pytest.approx(math.sqrt(variance * rate.noise_gain()), rel=0.01)


SIGMA_MC = math.hypot(math.radians(0.01), 2 * math.pi / 409600 / math.sqrt(12))


@pytest.mark.parametrize(
    "rate, noise_filter",
    [
        ("{kind: lowpass, cutoff_hz: 20}", lowpass(0.01, 20.0)),
        # the observer's estimate answers angle noise as its correction's α–β–γ filter does
        ("{kind: observer, disturbance: acceleration, process_std: 3.0}", kalman(0.01, SIGMA_MC, 3.0, 3)),
    ],
)
def test_an_unsized_dead_zone_is_sized_from_each_runs_sensor(rate, noise_filter):
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        [
            "sensor.noise_std_deg=0.01",
            f"sensor.rate={rate}",
            "baseline=V",
            "controllers=[{name: V, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9], robust: {kind: dead_zone}}]",
        ],
    )
    law = runs([(config, [0])], 2)[0].run.controller.law
    t = config.tuning
    expected = [
        3.0
        * noise_band(
            math.radians(0.01),
            2 * math.pi / 409600,
            noise_filter,
            math.radians(t.e_range_deg),
            math.radians(t.e_dot_range_deg_s),
            lam,
        )
        for lam in (1.0, 1.9)
    ]
    np.testing.assert_allclose(law.dead_zone[0], expected, rtol=1e-9)  # the Riccati solution's rounding


def test_sigma_modification_with_a_dead_zone_step_by_hand():
    """Both at once: the law sees r_δ = 0.5 − 0.2 = 0.3, and leaks σ(Θ − Θ₀)."""
    law = _law(sigma=2.0, dead_zone=0.2)
    theta0, drift = law.theta0[0], np.linspace(-1.0, 1.0, 18)
    expected = theta0 + drift + DT / F * (X_BY_HAND * 0.3 - 2.0 * drift)
    np.testing.assert_allclose(_step(law, theta0 + drift), expected, rtol=0, atol=1e-14)


def test_a_controller_takes_each_modification_at_most_once():
    with pytest.raises(ConfigError, match="each modification at most once"):
        load_experiment(
            configs_dir() / "paper_handtuned.yaml", ["controllers.2.robust=[{kind: sigma, sigma: 1}, {kind: sigma, sigma: 2}]"]
        )


def test_a_paper_controller_built_alone_sizes_its_dead_zone_from_the_config():
    """control_law (one controller, no run planned) takes the config's sensing too."""
    config = load_experiment(configs_dir() / "paper_handtuned.yaml")
    law = control_law(next(c for c in config.controllers if c.name == "IT2 varying"), config, 2)
    assert law.dead_zone.shape == (1, 2) and np.all(law.dead_zone > 0) and np.all(law.sigma == 0.03)
