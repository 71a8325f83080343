"""Controllers of Sec. 4.2–4.4, checked against the thesis's formulas written out independently."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.control import (
    PD,
    FixedFuzzy,
    MultiSine,
    PointToPoint,
    RateEstimator,
    TrackingController,
    VaryingFuzzy,
    sine,
)
from mrrsim.fuzzy import macvicar_whelan_rule_base
from mrrsim.fuzzy.macvicar_whelan import A1, A2

E_SCALE, ED_SCALE, GAIN, M, N = 0.1, 0.4, 7.0, 0.45, 0.6


def _errors():
    rng = np.random.default_rng(4)
    return rng.uniform(-0.15, 0.15, (3, 2)), rng.uniform(-0.5, 0.5, (3, 2))


def _mn_by_hand(sets, x):
    """(4.7) rule by rule: m Σf̲ⁱuⁱ/Σf̲ⁱ + n Σf̄ⁱuⁱ/Σf̄ⁱ with uⁱ = aⁱ₁e_n + aⁱ₂ė_n (Table 4.2)."""
    rb = macvicar_whelan_rule_base(sets)
    out = np.zeros(x.shape[:-1])
    for idx in np.ndindex(*x.shape[:-1]):
        lo, up = rb.firing_interval(x[idx])
        u = np.array(A1) * x[idx][0] + np.array(A2) * x[idx][1]
        out[idx] = M * (lo @ u) / lo.sum() + N * (up @ u) / up.sum()
    return out


def test_references_rates_equal_finite_differences():
    """(4.51) q_d = A sin(2πft) with A = 90°, f = 0.05 Hz; multi-sine and minimum-jerk rates by differences."""
    ref = sine(np.pi / 2, 0.05, 2)
    q, qd = ref(2.5)
    assert q == pytest.approx([np.pi / 2 * np.sin(2 * np.pi * 0.05 * 2.5)] * 2)
    refs = [
        ref,
        MultiSine([[0.3, 0.1], [0.2, 0.4]], [[0.1, 0.2], [0.5, 0.05]], [[0, 1], [2, 0]], [0.1, -0.2]),
        PointToPoint([0.0, 1.0], [1.0, -0.5], duration=2.0, t0=0.5),
    ]
    h = 1e-6
    for r in refs:
        for t in (0.3, 0.9, 1.7, 2.49):
            fd = (r(t + h)[0] - r(t - h)[0]) / (2 * h)
            assert r(t)[1] == pytest.approx(fd, rel=1e-6, abs=1e-8)
    p2p = refs[2]
    assert p2p(0.0)[0] == pytest.approx([0.0, 1.0]) and p2p(3.0)[0] == pytest.approx([1.0, -0.5])
    assert p2p(3.0)[1] == pytest.approx([0.0, 0.0])


def test_rate_estimator_difference_and_filter():
    """Backward difference is exact on a ramp; the low-pass tends to it with α = 1 − exp(−2πf_cT)."""
    est = RateEstimator(0.01)
    est.reset(np.zeros((1, 2)), np.array([[5.0, 5.0]]))
    assert est(np.zeros((1, 2))).tolist() == [[5.0, 5.0]]  # first tick: the assumed rate
    for k in range(1, 4):
        rate = est(np.array([[0.02 * k, -0.01 * k]]))
    assert rate == pytest.approx(np.array([[2.0, -1.0]]))
    lp = RateEstimator(0.01, cutoff_hz=5.0)
    lp.reset(np.zeros((1, 1)))
    lp(np.zeros((1, 1)))
    first = lp(np.array([[0.01]]))
    assert first[0, 0] == pytest.approx(1.0 - np.exp(-2 * np.pi * 5.0 * 0.01))


def test_pd():
    """u_PD = Kp·e + Kd·ė per joint (Sec. 4.4.1)."""
    e, ed = _errors()
    tau, parts = PD([3.0, 4.0], [0.5, 0.25])(e, ed, 0.01)
    np.testing.assert_allclose(tau, e * [3.0, 4.0] + ed * [0.5, 0.25])
    assert parts["u_pd"] is tau


@pytest.mark.parametrize("sets", ["it2", "t1"])
def test_fixed_fuzzy_is_pd_plus_gain_times_4_7(sets):
    """τ = u_PD + K_u·(4.7) on clipped normalised errors; T1 sets make it k·T1 with k = m + n."""
    e, ed = _errors()
    pd = PD(2.0, 0.3)
    tau, parts = FixedFuzzy(pd, sets, E_SCALE, ED_SCALE, GAIN, M, N)(e, ed, 0.01)
    x = np.clip(np.stack([e / E_SCALE, ed / ED_SCALE], -1), -1, 1)
    np.testing.assert_allclose(tau, 2.0 * e + 0.3 * ed + GAIN * _mn_by_hand(sets, x), rtol=1e-12)
    assert np.all(np.abs(parts["e_n"]) <= 1) and parts["f_lower"].shape == (3, 2, 9)


def test_fixed_fuzzy_accepts_any_engine():
    """Type reducers compared in closed loop: KM through the same controller equals K_u·(y_l + y_r)/2."""
    e, ed = _errors()
    from mrrsim.fuzzy import FuzzySystem

    law = FixedFuzzy(PD(0.0, 0.0), "it2", E_SCALE, ED_SCALE, GAIN, M, N, engine="km")
    tau, _ = law(e, ed, 0.01)
    x = np.clip(np.stack([e / E_SCALE, ed / ED_SCALE], -1), -1, 1)
    np.testing.assert_allclose(tau, GAIN * FuzzySystem(macvicar_whelan_rule_base("it2"), "km").evaluate(x))


@pytest.mark.parametrize("sets", ["it2", "t1"])
def test_varying_regressor_times_table_4_2_is_the_fixed_controller(sets):
    """The reading X = [φe_n, φė_n], φ = m·w̲ + n·w̄: X·Θ₀ with Θ₀ from Table 4.2 is (4.7)."""
    e, ed = _errors()
    law = VaryingFuzzy(PD(0, 0), sets, E_SCALE, ED_SCALE, GAIN, M, N, f=10.0, lam=[0.01, 0.02])
    x = np.clip(np.stack([e / E_SCALE, ed / ED_SCALE], -1), -1, 1)
    big_x, _, _ = law.regressor(x)
    np.testing.assert_allclose(big_x @ law.theta0, _mn_by_hand(sets, x), rtol=1e-12)


@pytest.mark.parametrize("f", [np.linspace(1.0, 3.0, 18), 10.0], ids=["diagonal F", "F = f·I"])
def test_gradient_law_updates_theta_by_f_inverse_x_transpose_r(f):
    """Θ̇ = F⁻¹Xᵀr (4.50, gradient reading), Euler over one period; per joint and shared."""
    e, ed = _errors()
    dt, lam = 0.01, np.array([0.01, 0.02])
    for shared in (False, True):
        law = VaryingFuzzy(PD(0, 0), "it2", E_SCALE, ED_SCALE, GAIN, M, N, f=f, lam=lam, shared=shared)
        law.reset(3, 2)
        tau, parts = law(e, ed, dt)
        x = np.clip(np.stack([e / E_SCALE, ed / ED_SCALE], -1), -1, 1)
        big_x, _, _ = law.regressor(x)
        r = x[..., 1] + lam * x[..., 0]
        xtr = big_x * r[..., None]
        if shared:
            xtr = xtr.sum(axis=1)
        theta = law.theta0 + dt * xtr / f
        th = theta[:, None, :] if shared else theta
        np.testing.assert_allclose(parts["theta"], np.broadcast_to(th, (3, 2, 18)))  # shared: same for both joints
        np.testing.assert_allclose(tau, GAIN * (big_x * th).sum(-1))


def test_algebraic_law_gives_x_f_inverse_x_transpose_r():
    """(4.50) read literally, per joint with F = f·I: u_fuzzy = K_u·‖X‖²·r/f, whatever Θ₀."""
    e, ed = _errors()
    law = VaryingFuzzy(PD(0, 0), "it2", E_SCALE, ED_SCALE, GAIN, M, N, f=10.0, lam=[0.01, 0.02], law="algebraic")
    law.reset(3, 2)
    tau, parts = law(e, ed, 0.01)
    big_x, _, _ = law.regressor(np.clip(np.stack([e / E_SCALE, ed / ED_SCALE], -1), -1, 1))
    np.testing.assert_allclose(tau, GAIN * (big_x**2).sum(-1) * parts["r"] / 10.0)


def test_bad_adaptation_settings_raise():
    with pytest.raises(ValueError, match="adaptation law must be 'gradient' or 'algebraic'"):
        VaryingFuzzy(PD(0, 0), "it2", 1, 1, 1, M, N, f=1.0, lam=0.1, law="newton")
    with pytest.raises(ValueError, match="F must be"):
        VaryingFuzzy(PD(0, 0), "it2", 1, 1, 1, M, N, f=-1.0, lam=0.1)


def test_tracking_controller_standalone_like_on_the_dsp():
    """reset(q) then step(t, q) each tick, with plain (J,) arrays, as outside the simulator."""
    controller = TrackingController(PD([10.0, 10.0], [1.0, 1.0]), sine(np.pi / 2, 0.05, 2), period=0.01)
    controller.reset([0.0, 0.0])
    tau = controller.step(0.01, [0.0, 0.0])
    q_d, qd_d = sine(np.pi / 2, 0.05, 2)(0.01)
    assert tau.shape == (2,)
    # first tick: the rate estimate is the reference's initial rate (assumed on track)
    np.testing.assert_allclose(tau, 10.0 * q_d + 1.0 * (qd_d - sine(np.pi / 2, 0.05, 2)(0.0)[1]))


def test_group_rows_equal_the_controllers_run_alone():
    """A FuzzyPDGroup row is exactly its controller alone: PD (K_u = 0), fixed (4.7) and varying."""
    from mrrsim.control import FuzzyPDGroup

    e, ed = _errors()
    pd = PD([2.0, 3.0], [0.3, 0.2])
    group = FuzzyPDGroup(
        pd,
        ["t1", "it2", "it2"],
        E_SCALE,
        ED_SCALE,
        [[0.0, 0.0], [GAIN, GAIN], [GAIN, GAIN]],
        M,
        N,
        f=10.0,
        lam=[[0, 0], [0, 0], [0.01, 0.02]],
        adaptation=["none", "none", "gradient"],
        shared=[False] * 3,
    )
    group.reset(3, 2)
    varying = VaryingFuzzy(pd, "it2", E_SCALE, ED_SCALE, GAIN, M, N, f=10.0, lam=[0.01, 0.02])
    varying.reset(1, 2)
    fixed = FixedFuzzy(pd, "it2", E_SCALE, ED_SCALE, GAIN, M, N)
    for _ in range(3):  # a few ticks, so that the varying row's Θ has moved
        tau, _ = group(e, ed, 0.01)
        want_v, _ = varying(e[2:], ed[2:], 0.01)
    np.testing.assert_allclose(tau[0], pd(e[:1], ed[:1], 0.01)[0][0], rtol=1e-12)
    np.testing.assert_allclose(tau[1], fixed(e[1:2], ed[1:2], 0.01)[0][0], rtol=1e-12)
    np.testing.assert_allclose(tau[2], want_v[0], rtol=1e-12)


def test_it2_controller_tends_to_t1_as_the_footprint_vanishes():
    """Sec. 4.2.1: removing the FOUs turns the IT2 TSK controller (4.7) into the T1 one (weight k = m + n)."""
    e, ed = _errors()
    t1, _ = FixedFuzzy(PD(0, 0), "t1", E_SCALE, ED_SCALE, GAIN, M, N)(e, ed, 0.01)
    gaps = []
    for fou in (0.2, 0.02, 0.002):
        it2, _ = FixedFuzzy(PD(0, 0), "it2", E_SCALE, ED_SCALE, GAIN, M, N, fou=fou)(e, ed, 0.01)
        gaps.append(np.abs(it2 - t1).max())
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 1e-2 * GAIN


def test_group_rows_with_their_own_m_n_and_gains_equal_the_controllers_alone():
    """Rows of different tunings (a sweep's points in one group): each row with its own Kp, Kd,
    m and n gives exactly the fixed controller (4.7) with that tuning."""
    from mrrsim.control import FuzzyPDGroup

    e, ed = _errors()
    tunings = [(2.0, 0.3, 0.2, 0.9), (5.0, 0.1, 0.7, 0.4), (1.0, 0.5, M, N)]
    kp, kd = np.array([[t[0]] * 2 for t in tunings]), np.array([[t[1]] * 2 for t in tunings])
    group = FuzzyPDGroup(
        PD(kp, kd),
        ["it2", "t1", "it2"],
        E_SCALE,
        ED_SCALE,
        [[GAIN, GAIN]] * 3,
        [t[2] for t in tunings],
        [t[3] for t in tunings],
        f=10.0,
        lam=[[0, 0]] * 3,
        adaptation=["none"] * 3,
        shared=[False] * 3,
    )
    group.reset(3, 2)
    tau, _ = group(e, ed, 0.01)
    for row, (sets, (p, d, m, n)) in enumerate(zip(["it2", "t1", "it2"], tunings)):
        alone, _ = FixedFuzzy(PD([p, p], [d, d]), sets, E_SCALE, ED_SCALE, GAIN, m, n)(
            e[row : row + 1], ed[row : row + 1], 0.01
        )
        np.testing.assert_allclose(tau[row], alone[0], rtol=1e-12)
    with pytest.raises(ValueError, match="m and n must be one number or one per row"):
        FuzzyPDGroup(
            PD(1, 1), ["it2"] * 3, E_SCALE, ED_SCALE, GAIN, [0.1, 0.2], 0.5, 10.0, [0, 0], ["none"] * 3, [False] * 3
        )
