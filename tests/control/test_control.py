"""Controllers of Sec. 4.2–4.4, checked against the thesis's formulas written out independently."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.control import PD, FuzzyPD, MultiSine, PointToPoint, Stack, TrackingController, sine
from mrrsim.control.rate import lowpass
from mrrsim.fuzzy import FuzzySystem, macvicar_whelan_rule_base
from mrrsim.fuzzy.macvicar_whelan import A1, A2

E_SCALE, ED_SCALE, GAIN, M, N = 0.1, 0.4, 7.0, 0.45, 0.6


def _errors():
    rng = np.random.default_rng(4)
    return rng.uniform(-0.15, 0.15, (3, 2)), rng.uniform(-0.5, 0.5, (3, 2))


def _mn_by_hand(sets, x, m=M, n=N, a1=A1, a2=A2, fou=0.2):
    """(4.7) rule by rule: m Σf̲ⁱuⁱ/Σf̲ⁱ + n Σf̄ⁱuⁱ/Σf̄ⁱ with uⁱ = aⁱ₁e_n + aⁱ₂ė_n (Table 4.2)."""
    rb = macvicar_whelan_rule_base(sets, fou=fou)
    out = np.zeros(x.shape[:-1])
    for idx in np.ndindex(*x.shape[:-1]):
        lo, up = rb.firing_interval(x[idx])
        u = np.array(a1) * x[idx][0] + np.array(a2) * x[idx][1]
        out[idx] = m * (lo @ u) / lo.sum() + n * (up @ u) / up.sum()
    return out


def _law(sets, kp=0.0, kd=0.0, gain=GAIN, m=M, n=N, engine="tsk5", **kw):
    """A fuzzy-PD law with one row per entry of ``sets``."""
    params = {"m": m, "n": n} if engine in ("tsk4", "tsk5") else {}
    bases = [macvicar_whelan_rule_base(s) for s in sets]
    return FuzzyPD(bases, engine, kp, kd, gain, E_SCALE, ED_SCALE, params, **kw)


def _x(e, ed, e_scale=E_SCALE, ed_scale=ED_SCALE):
    return np.clip(np.stack([e / e_scale, ed / ed_scale], -1), -1, 1)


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


def _estimates(cutoff_hz, angles):
    """The controller's rate estimates (its kernel's) for angles (ticks, J) measured from t = 0 on a
    reference at rest."""
    rate = None if cutoff_hz is None else lowpass(0.01, cutoff_hz)
    controller = TrackingController(PD(0.0, 0.0), sine(0.0, 0.05, angles.shape[1]), 0.01, rate)
    controller.reset(angles[0])
    out = []
    for k, q in enumerate(angles):
        controller.step(0.01 * k, q)
        out.append(controller.last["qd_est"][0].copy())
    return np.array(out)


def test_rate_estimator_difference_and_filter():
    """Backward difference is exact on a ramp; the low-pass tends to it with α = 1 − exp(−2πf_cT)."""
    ramp = np.array([[0.02 * k, -0.01 * k] for k in range(4)])
    rates = _estimates(None, ramp)
    assert rates[0].tolist() == [0.0, 0.0]  # first tick: the reference's rate at reset
    assert rates[-1] == pytest.approx([2.0, -1.0])
    first = _estimates(5.0, np.array([[0.0], [0.01]]))[1, 0]
    assert first == pytest.approx(1.0 - np.exp(-2 * np.pi * 5.0 * 0.01))


def test_pd():
    """u_PD = Kp·e + Kd·ė per joint (Sec. 4.4.1)."""
    e, ed = _errors()
    law = PD([3.0, 4.0], [0.5, 0.25])
    law.reset(*e.shape)
    tau, parts = law(e, ed, 0.01)
    np.testing.assert_allclose(tau, e * [3.0, 4.0] + ed * [0.5, 0.25], rtol=1e-15)
    np.testing.assert_array_equal(parts["u_pd"], tau)


@pytest.mark.parametrize("sets", ["it2", "t1"])
def test_fixed_fuzzy_is_pd_plus_gain_times_4_7(sets):
    """τ = u_PD + K_u·(4.7) on clipped normalised errors; T1 sets make it k·T1 with k = m + n."""
    e, ed = _errors()
    law = _law([sets], kp=2.0, kd=0.3)
    law.reset(3, 2)
    tau, parts = law(e, ed, 0.01)
    np.testing.assert_allclose(tau, 2.0 * e + 0.3 * ed + GAIN * _mn_by_hand(sets, _x(e, ed)), rtol=1e-12)
    assert np.all(np.abs(parts["e_n"]) <= 1) and parts["f_lower"].shape == (3, 2, 9)
    assert "theta" not in parts and law.row_parts(0) is None  # a fixed law reports no Θ at all


@pytest.mark.parametrize("engine", ["km", "ekm", "eiasc", "wu_mendel", "tsk1", "nie_tan"])
def test_any_engine_runs_in_the_law_as_the_fuzzy_core_evaluates_it(engine):
    """Type reducers compared in closed loop: the law's fuzzy part is K_u times the engine's output
    through FuzzySystem (for KM, (y_l + y_r)/2, tested against brute force in test_system)."""
    e, ed = _errors()
    law = _law(["it2"], engine=engine)
    law.reset(3, 2)
    tau, _ = law(e, ed, 0.01)
    np.testing.assert_allclose(tau, GAIN * FuzzySystem(macvicar_whelan_rule_base("it2"), engine).evaluate(_x(e, ed)))


def _regressor(law, x):
    """X = [φe_n, φė_n] from the fuzzy core's engine weights φ of the law's rule base."""
    phi = law.engine.weights(law.rule_base.firing(x), **{k: v[:, None] for k, v in law.params.items()})
    return np.concatenate([x[..., :1] * phi, x[..., 1:] * phi], axis=-1)


@pytest.mark.parametrize("sets", ["it2", "t1"])
def test_regressor_times_table_4_2_is_the_fixed_controller(sets):
    """The reading X = [φe_n, φė_n], φ = m·w̲ + n·w̄: X·Θ₀ with Θ₀ from Table 4.2 is (4.7)."""
    e, ed = _errors()
    law = _law([sets], adaptation="gradient", lam=[0.01, 0.02])
    x = _x(e, ed)
    big_x = _regressor(law, x)
    np.testing.assert_allclose(law.theta0[0], np.concatenate([A1, A2]))
    np.testing.assert_allclose(big_x @ law.theta0[0], _mn_by_hand(sets, x), rtol=1e-12)


@pytest.mark.parametrize("f", [np.linspace(1.0, 3.0, 18), 10.0], ids=["diagonal F", "F = f·I"])
def test_gradient_law_updates_theta_by_f_inverse_x_transpose_r(f):
    """Θ̇ = F⁻¹Xᵀr (4.50, gradient reading), Euler over one period; per joint and shared."""
    e, ed = _errors()
    dt, lam = 0.01, np.array([0.01, 0.02])
    for shared in (False, True):
        law = _law(["it2"], lam=lam, adaptation="gradient", shared=shared, f=[f])
        law.reset(3, 2)
        tau, parts = law(e, ed, dt)
        x = _x(e, ed)
        big_x = _regressor(law, x)
        r = x[..., 1] + lam * x[..., 0]
        xtr = big_x * r[..., None]
        if shared:
            xtr = xtr.sum(axis=1)
        theta = np.concatenate([A1, A2]) + dt * xtr / f
        th = theta[:, None, :] if shared else theta
        np.testing.assert_allclose(parts["theta"], np.broadcast_to(th, (3, 2, 18)))  # shared: same for both joints
        np.testing.assert_allclose(tau, GAIN * (big_x * th).sum(-1))


def test_gradient_law_with_a_full_f_matrix():
    """A non-diagonal F: Θ moves by dt·F⁻¹Xᵀr, the matrix solved by hand per joint."""
    e, ed = _errors()
    g = np.random.default_rng(8).normal(size=(18, 18))
    f = g @ g.T + 18 * np.eye(18)
    law = _law(["it2"], lam=0.5, adaptation="gradient", f=[f])
    law.reset(3, 2)
    _, parts = law(e, ed, 0.01)
    x = _x(e, ed)
    xtr = _regressor(law, x) * (x[..., 1] + 0.5 * x[..., 0])[..., None]
    want = np.concatenate([A1, A2]) + 0.01 * np.linalg.solve(f, xtr.reshape(-1, 18).T).T.reshape(3, 2, 18)
    np.testing.assert_allclose(parts["theta"], want, rtol=1e-12)


def test_algebraic_law_gives_x_f_inverse_x_transpose_r():
    """(4.50) read literally, per joint with F = f·I: u_fuzzy = K_u·‖X‖²·r/f, whatever Θ₀."""
    e, ed = _errors()
    law = _law(["it2"], lam=[0.01, 0.02], adaptation="algebraic", f=10.0)
    law.reset(3, 2)
    tau, parts = law(e, ed, 0.01)
    x = _x(e, ed)
    big_x = _regressor(law, x)
    np.testing.assert_allclose(tau, GAIN * (big_x**2).sum(-1) * parts["r"] / 10.0)


def test_bad_law_settings_raise():
    with pytest.raises(ValueError, match="adaptation law must be one of"):
        _law(["it2"], adaptation="newton")
    with pytest.raises(ValueError, match="F must be"):
        _law(["it2"], adaptation="gradient", f=-1.0)
    with pytest.raises(ValueError, match="'km' is not linear in the consequents"):
        _law(["it2"], engine="km", adaptation="gradient")
    with pytest.raises(ValueError, match=r"takes parameters \['m', 'n'\]"):
        FuzzyPD([macvicar_whelan_rule_base("it2")], "tsk5", 0, 0, 1, 1, 1, {})
    with pytest.raises(ValueError, match="one value or one per row"):
        _law(["it2"] * 3, m=[0.1, 0.2])


def test_tracking_controller_standalone_like_on_the_dsp():
    """reset(q) then step(t, q) each tick, with plain (J,) arrays, as outside the simulator."""
    controller = TrackingController(PD([10.0, 10.0], [1.0, 1.0]), sine(np.pi / 2, 0.05, 2), period=0.01)
    controller.reset([0.0, 0.0])
    tau = controller.step(0.01, [0.0, 0.0])
    q_d, qd_d = sine(np.pi / 2, 0.05, 2)(0.01)
    assert tau.shape == (2,)
    # first tick: the rate estimate is the reference's initial rate (assumed on track)
    np.testing.assert_allclose(tau, 10.0 * q_d + 1.0 * (qd_d - sine(np.pi / 2, 0.05, 2)(0.0)[1]))


#: Three controllers with everything their own: sets, FOU, consequents, Kp, Kd, K_u, m, n, ranges,
#: Λ, F and adaptation law (one row each).
ROWS = [
    dict(
        sets="it2",
        fou=0.2,
        a1=A1,
        a2=A2,
        kp=2.0,
        kd=0.3,
        gain=7.0,
        m=0.45,
        n=0.6,
        es=0.1,
        eds=0.4,
        lam=0.0,
        adaptation="none",
        f=10.0,
    ),
    dict(
        sets="t1",
        fou=0.2,
        a1=np.roll(A1, 2),
        a2=A2,
        kp=5.0,
        kd=0.1,
        gain=3.0,
        m=0.7,
        n=0.4,
        es=0.2,
        eds=0.3,
        lam=0.5,
        adaptation="gradient",
        f=4.0,
    ),
    dict(
        sets="it2",
        fou=0.1,
        a1=A1,
        a2=np.roll(A2, 1),
        kp=1.0,
        kd=0.5,
        gain=9.0,
        m=0.2,
        n=0.9,
        es=0.05,
        eds=0.6,
        lam=1.5,
        adaptation="gradient",
        f=np.linspace(1, 2, 18),
    ),
]


def _rows_law(rows):
    keys = ("kp", "kd", "gain", "es", "eds", "lam")
    per_joint = {k: np.array([[r[k]] * 2 for r in rows]) for k in keys}
    return FuzzyPD(
        [macvicar_whelan_rule_base(r["sets"], fou=r["fou"], a1=r["a1"], a2=r["a2"]) for r in rows],
        "tsk5",
        per_joint["kp"],
        per_joint["kd"],
        per_joint["gain"],
        per_joint["es"],
        per_joint["eds"],
        {"m": [r["m"] for r in rows], "n": [r["n"] for r in rows]},
        lam=per_joint["lam"],
        adaptation=[r["adaptation"] for r in rows],
        f=[r["f"] for r in rows],
    )


def test_rows_with_every_parameter_their_own_equal_each_controller_alone():
    """A law of three rows, each with its own sets, FOU, consequents, gains, m, n, ranges, Λ, F and
    law, gives each row exactly what that controller alone gives, tick after tick (Θ moving); the
    fixed row is also (4.7) by hand."""
    e, ed = _errors()
    group = _rows_law(ROWS)
    group.reset(3, 2)
    alone = [_rows_law([r]) for r in ROWS]
    for law in alone:
        law.reset(1, 2)
    for _ in range(3):
        tau, parts = group(e, ed, 0.01)
        for b, law in enumerate(alone):
            want, own = law(e[b : b + 1], ed[b : b + 1], 0.01)
            np.testing.assert_allclose(tau[b], want[0], rtol=1e-12)
            if "theta" in own:
                np.testing.assert_allclose(parts["theta"][b], own["theta"][0], rtol=1e-12)
    r = ROWS[0]
    by_hand = (
        r["kp"] * e[0] + r["kd"] * ed[0] + r["gain"] * _mn_by_hand("it2", _x(e[:1], ed[:1], 0.1, 0.4), 0.45, 0.6)[0]
    )
    np.testing.assert_allclose(tau[0], by_hand, rtol=1e-12)
    assert group.row_parts(0) == frozenset({"u_pd", "u_fuzzy", "e_n", "e_dot_n", "f_lower", "f_upper"})
    assert group.row_parts(1) is None  # an adapting row reports Θ and r too


def test_stack_gives_each_law_its_rows_and_says_which_parts_each_row_has():
    """PD rows and fuzzy rows interleaved in one Stack: each row's torque is its own law's, a part
    one law lacks is NaN in the other's rows, and row_parts says so."""
    e, ed = _errors()
    pd, fuzzy = PD(2.0, 0.3), _law(["it2", "t1"], kp=1.0, kd=0.1, adaptation=["none", "gradient"], lam=0.5)
    stack = Stack([(pd, [1]), (fuzzy, [0, 2])])
    stack.reset(3, 2)
    tau, parts = stack(e, ed, 0.01)
    fuzzy_alone = _law(["it2", "t1"], kp=1.0, kd=0.1, adaptation=["none", "gradient"], lam=0.5)
    fuzzy_alone.reset(2, 2)
    want, _ = fuzzy_alone(e[[0, 2]], ed[[0, 2]], 0.01)
    np.testing.assert_allclose(tau[[0, 2]], want, rtol=1e-15)
    np.testing.assert_allclose(tau[1], 2.0 * e[1] + 0.3 * ed[1], rtol=1e-15)
    assert np.isnan(parts["f_lower"][1]).all() and not np.isnan(parts["f_lower"][[0, 2]]).any()
    assert stack.row_parts(1) == {"u_pd"} and "theta" not in stack.row_parts(0) and stack.row_parts(2) == set(parts)
    with pytest.raises(ValueError, match="rows must be 0 … 3, each once"):
        Stack([(pd, [0, 1]), (fuzzy, [1, 2])])


def test_it2_controller_tends_to_t1_as_the_footprint_vanishes():
    """Sec. 4.2.1: removing the FOUs turns the IT2 TSK controller (4.7) into the T1 one (weight k = m + n)."""
    e, ed = _errors()
    t1 = _law(["t1"])
    t1.reset(3, 2)
    want, _ = t1(e, ed, 0.01)
    gaps = []
    for fou in (0.2, 0.02, 0.002):
        it2 = FuzzyPD(
            [macvicar_whelan_rule_base("it2", fou=fou)], "tsk5", 0, 0, GAIN, E_SCALE, ED_SCALE, {"m": M, "n": N}
        )
        it2.reset(3, 2)
        gaps.append(np.abs(it2(e, ed, 0.01)[0] - want).max())
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 1e-2 * GAIN
