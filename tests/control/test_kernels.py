"""The laws' kernels (mrrsim.control.kernels) against the NumPy oracle (tests/oracles/laws.py).

Both run on the same recorded inputs (e, ė and the joint state, from a noisy closed-loop run) and
their torques and parts must agree within 1e-12 of each part's scale. The laws are made by the
experiment layer's own construction (``experiment.build.stacked_law``); the closed-loop suite is
held to the golden file by the regression test. A one-ulp difference can flip an encoder count,
so closed-loop runs are not compared bitwise.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from custom_laws import Scaled
from mrrsim.config import load_experiment
from mrrsim.control import CONTROLLERS, FuzzyPD, JointState, MultiSine, PointToPoint, Stack, TrackingController, sine
from mrrsim.control.rate import lowpass
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import controller_row, stacked_law
from mrrsim.fuzzy import (
    ENGINES,
    TNORMS,
    CoverageError,
    Gaussian,
    GaussianFarthestMean,
    GaussianPlateau,
    GeneralizedBell,
    IntervalSet,
    SectorWeight,
    VShape,
    macvicar_whelan_rule_base,
    triangular,
)
from mrrsim.resources import configs_dir
from law_entries import ROBUST, VARYING, fixed_entries
from oracles.laws import RateOracle, oracle

PAPER = configs_dir() / "paper_handtuned.yaml"
RULES_FILE = Path(__file__).parents[2] / "examples" / "fuzzy" / "controller_it2.fis"
PERIOD = 0.01


@pytest.fixture(scope="module")
def recorded():
    """(e, ė, q_meas, q̇_est, q̇_d), each (ticks, 4, 2): two runs of each robot, 0.05° noise, 3 s."""
    config = load_experiment(
        PAPER,
        [
            "sim.duration=3",
            "sensor.noise_std_deg=0.05",
            "controllers=[{name: PD, type: pd}, {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}]",
            "baseline=PD",
        ],
    )
    traces = [r.trace for r in run_suite(config, progress=False)]
    return [np.stack([getattr(t, k) if k in ("q_meas", "qd_d") else t.controller[k] for t in traces], axis=1)
            for k in ("e", "e_dot", "q_meas", "qd_est", "qd_d")]  # fmt: skip


def _entries() -> dict[str, list[dict]]:
    """Controller rows (as YAML entries) of every kind: every engine, adaptation law and robust
    modification, T1 and IT2 sets, F diagonal or full, the compensator."""
    fixed, varying, robust = fixed_entries(with_t1=False), VARYING, ROBUST
    return {
        "pd": [{"type": "pd"}, {"type": "pd", "tuning": {"kp": [200.0, 100.0]}}],
        "joint-space baselines": BASELINES,
        "fixed, every engine": fixed,
        "t1 engine": [{"type": "fuzzy_fixed", "sets": "t1", "engine": "t1"}],
        "varying, t1 and it2 sets": [varying, {**varying, "sets": "t1"}],
        "varying, each robust modification": [{**varying, "robust": r} for r in robust],
        "varying, every modification at once": [{**varying, "robust": robust}],
        "varying, shared and algebraic": [{**varying, "shared_theta": True}, {**varying, "law": "algebraic"}],
        "varying, non-uniform F": [{**varying, "tuning": {"adaptation_gain": np.linspace(5, 20, 18).tolist()}}],
        "compensator": [
            {**varying, "compensator": {}},
            {"type": "fuzzy_fixed", "sets": "it2", "compensator": {"robust": [robust[1], robust[2]]}},
            {"type": "fuzzy_fixed", "sets": "t1", "compensator": {"robust": {"kind": "dead_zone", "width": 0.01}}},
        ],
        "km with compensator": [{"type": "fuzzy_fixed", "sets": "it2", "engine": "km", "compensator": {"robust": robust[0]}}],
        "a rules_file's base (6 rules of trapezoids, a Gaussian, a bell; Θ of 12)": [
            {"type": "fuzzy_fixed", "sets": "it2", "rules_file": str(RULES_FILE)},
            {"type": "fuzzy_fixed", "sets": "it2", "rules_file": str(RULES_FILE), "engine": "eiasc"},
        ],
        "a rules_file's base, adapted": [
            {**varying, "rules_file": str(RULES_FILE), "engine": "tsk5"},
            {**varying, "rules_file": str(RULES_FILE), "engine": "tsk5", "rules_inputs": ["de_n", "e_n"]},
        ],
    }  # fmt: skip


def _terms(kind: str) -> list:
    """NB, ZE, PB of one membership class on [-1, 1] (an IT2 pair where the class has one)."""
    if kind == "gaussian":
        return [Gaussian(c, 0.4) for c in (-1.0, 0.0, 1.0)]
    if kind == "bell":
        return [GeneralizedBell(0.5, 2.0, c) for c in (-1.0, 0.0, 1.0)]
    if kind == "uncertain mean":
        return [IntervalSet(GaussianFarthestMean(c - 0.1, c + 0.1, 0.4), GaussianPlateau(c - 0.1, c + 0.1, 0.4))
                for c in (-1.0, 0.0, 1.0)]  # fmt: skip
    if kind == "v shape":
        return [VShape(0.0, 1.0), triangular(-1.0, 0.0, 1.0), VShape(0.5, 0.5)]
    return [SectorWeight(1.0, 0.2, 0.3, 0.2, 1.0, 0.0, c) for c in (0.0, 1.0)] + [Gaussian(0.0, 0.5)]  # sectors


def _direct(kind: str, tnorm: str, engine: str) -> FuzzyPD:
    """A varying (or, for a type reducer, fixed) law of sets no config makes, built directly."""
    terms = _terms(kind)
    base = macvicar_whelan_rule_base("it2" if kind == "uncertain mean" else "t1", tnorm=tnorm, terms=[terms, terms])
    params = {"m": 0.45, "n": 0.55} if "m" in ENGINES[engine].params else {}
    scales = {"e_scale": np.radians(2.0), "e_dot_scale": np.radians(10.0)}
    adaptation = "gradient" if ENGINES[engine].linear else "none"
    return FuzzyPD([base], engine, 150.0, 15.0, 10.0, **scales, params=params, lam=[1.0, 1.9], adaptation=adaptation)


def _full_f() -> FuzzyPD:
    """A varying law with a full (non-diagonal) positive definite F and σ-modification: no config makes one."""
    f = np.eye(18) * 10 + 0.5
    scales = {"e_scale": np.radians(2.0), "e_dot_scale": np.radians(10.0)}
    return FuzzyPD([macvicar_whelan_rule_base("it2")], "tsk5", 150.0, 15.0, 10.0, **scales,
                   params={"m": 0.45, "n": 0.55}, lam=[1.0, 1.9], adaptation="gradient", f=f, sigma=0.2)  # fmt: skip


def _law(entries: list[dict], n_joints: int = 2):
    """One law whose rows are entries (each with the paper's tuning), built as the experiment builds a
    tracking group's law."""
    config = load_experiment(PAPER, [])
    rows = []
    for i, entry in enumerate(entries):
        cfg = CONTROLLERS[entry["type"]].config.model_validate({"name": f"c{i}", **entry})
        rows.append(controller_row(config, cfg, n_joints))
    return stacked_law(rows, n_joints)[0]


#: Every joint-space baseline and option (mrrsim.control.baseline), two rows of some.
BASELINES = [
    {"type": "pid", "ki": 900.0, "integral_limit": 3.0}, {"type": "pid", "ki": [400.0, 90.0], "integral_limit": [1.0, 20.0]},
    {"type": "pd_gravity"}, {"type": "pd_friction"}, {"type": "pd_friction", "gravity": True, "friction_velocity": "estimate"},
    {"type": "computed_torque", "bandwidth_hz": 4.0}, {"type": "computed_torque", "bandwidth_hz": 2.0, "friction": False},
    {"type": "sliding_mode", "slope": 8.0, "switching_gain": 15.0, "boundary_layer_deg_s": 3.0},
    {"type": "sliding_mode", "slope": 8.0, "switching_gain": 300.0, "boundary_layer_deg_s": 2.0, "uses_model": True,
     "friction": True, "friction_smoothing_deg_s": 0.5},
]  # fmt: skip


def model_state(k: int, q, qd, qd_d) -> JointState:
    """The state at tick k with model terms drawn for it (the kernels take them as inputs): q̈_d,
    g, c + g, an M positive definite and friction coefficients ≥ 0, each (B, J), (B, J, J) or (B, J, 2)."""
    rng = np.random.default_rng(k)
    b, j = q.shape
    root = rng.normal(size=(b, j, j))
    mass = root @ root.transpose(0, 2, 1) + np.eye(j)
    return JointState(q, qd, qd_d, rng.normal(size=(b, j)), 10 * rng.normal(size=(b, j)), 10 * rng.normal(size=(b, j)),
                      mass, np.abs(rng.normal(5.0, 2.0, size=(b, j, 2))))  # fmt: skip


def _agree(expected, value, what: str) -> None:
    """Within 1e-12 of the oracle's scale, NaN where NaN."""
    a, b = np.asarray(expected), np.asarray(value)
    scale = np.nanmax(np.abs(a)) if np.any(np.isfinite(a)) else 0.0
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12 * scale, equal_nan=True, err_msg=what)


def _against_oracle(make, recorded, rows: int) -> None:
    """300 ticks of the law's kernels and of its oracle on the recorded inputs, every row over four runs."""
    e, e_dot, q, qd, qd_d = (np.concatenate([v] * rows, axis=1) for v in recorded)
    batch = e.shape[1]
    law = make()
    law.reset(batch, 2)
    expected = oracle(law, batch, 2)
    for k in range(e.shape[0]):
        state = model_state(k, q[k], qd[k], qd_d[k]) if law.reads_state else None
        tau, parts = expected(e[k], e_dot[k], PERIOD, state)
        tau_k, parts_k = law(e[k], e_dot[k], PERIOD, state=state)
        _agree(tau, tau_k, f"tau at tick {k}")
        assert set(parts_k) == set(parts)
        for key in parts:
            _agree(parts[key], parts_k[key], f"{key} at tick {k}")


@pytest.mark.parametrize("kind", list(_entries()))
def test_every_law_kind_agrees_with_the_oracle_on_recorded_inputs(kind, recorded):
    """Every row of every law kind, four recorded runs per row (so each row's parameters broadcast
    over several runs as the loop batches them), 300 ticks of adaptation: τ and every part."""
    entries = _entries()[kind]
    _against_oracle(lambda: _law(entries * 4), recorded, len(entries))


@pytest.mark.parametrize(
    "kind, tnorm, engine",
    [(k, t, e) for k in ("gaussian", "bell", "uncertain mean", "v shape", "sectors") for t, e in
     (("product", "tsk5"), ("minimum", "km"))] + [("gaussian", "minimum", "wu_mendel"), ("bell", "product", "t1")],
)  # fmt: skip
def test_every_membership_class_and_tnorm_runs_in_the_kernel(kind, tnorm, engine, recorded):
    """Membership functions no config makes (Gaussian, generalized bell, the uncertain-mean pair,
    V shapes beside a triangle, Chua's sector weights) under both t-norms agree with the oracle, whose
    memberships are the fuzzy core's NumPy classes."""
    _against_oracle(lambda: _direct(kind, tnorm, engine), recorded, 1)


@pytest.mark.parametrize("tnorm", list(TNORMS))
def test_every_tnorm_fires_the_kernel_as_the_rule_base_does(tnorm, recorded):
    """Contract over the t-norm registry: a varying law and a KM law of each t-norm agree with the
    oracle, whose firing is the rule base's own (the registered ufunc)."""
    for engine in ("tsk5", "km"):
        _against_oracle(lambda: _direct("gaussian", tnorm, engine), recorded, 1)


def test_a_full_f_with_sigma_agrees_with_the_oracle(recorded):
    """A full (non-diagonal) F, which no config makes, with σ-modification."""
    _against_oracle(_full_f, recorded, 1)


def test_state_lives_in_the_workspace_and_reset_restores_it():
    """FuzzyPD.theta and RBFCompensator.weights are views of the workspace, current after every tick,
    and a reset starts the adaptation again from Θ₀ and Ŵ₀ = 0."""
    law = _law([{"type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "compensator": {}}])
    controller = TrackingController(law, sine(np.pi / 2, 0.05, 2), PERIOD)
    theta0 = law.theta0.copy()
    for _ in range(2):
        controller.reset([0.01, -0.02])
        np.testing.assert_array_equal(law.theta[0, 0], theta0[0])
        assert not law.compensator.weights.any()
        for k in range(1, 50):
            controller.step(k * PERIOD, [0.02 * np.sin(0.1 * k), 0.01])
        assert not np.array_equal(law.theta[0, 0], theta0[0]) and law.compensator.weights.any()
        np.testing.assert_array_equal(controller.last["theta"], law.theta)
        assert np.shares_memory(law.theta, law.workspace.data)


def test_a_config_that_sets_sim_kernels_is_told_the_key_was_removed():
    """sim.kernels chose between the kernels and the NumPy laws; with one implementation per law it is gone."""
    with pytest.raises(Exception, match=r"sim\.kernels was removed: every control law now runs as its one compiled"):
        load_experiment(PAPER, ["sim.kernels=numpy"])


def test_a_users_law_runs_through_the_same_interface_alone_or_in_a_stack():
    """A user's NumPy law (no kernel), alone or stacked with a PD law: τ by hand, τ = gain·(e + 0.1ė)
    and the PD rows' Kp·e + Kd·ė."""
    reference = sine(0.2, 0.5, 2)
    pd = _law([{"type": "pd"}])
    for law, rows in ((Scaled(3.0), 1), (Stack([(Scaled(3.0), [0]), (pd, [1])]), 2)):
        controller = TrackingController(law, reference, PERIOD)
        controller.reset(np.zeros((rows, 2)))
        q = np.full((rows, 2), 0.01)
        tau = controller.step(PERIOD, q)
        q_d, qd_d = reference(PERIOD)
        e, e_dot = q_d - q, qd_d - reference(0.0)[1]  # the first tick's rate: the reference's at reset
        np.testing.assert_allclose(tau[0], 3.0 * (e[0] + 0.1 * e_dot[0]), rtol=1e-14)
        np.testing.assert_allclose(controller.last["u_user"][0], tau[0], rtol=1e-14)
        if rows == 2:
            np.testing.assert_allclose(tau[1], 150.0 * e[1] + 15.0 * e_dot[1], rtol=1e-14)  # the paper's Kp, Kd


def test_the_record_gathered_from_the_workspaces_equals_the_record_copied_series_by_series(monkeypatch):
    """The loop's record of the controllers' series, by one gather per workspace, equals the
    series-by-series copy (forced by finding no series in a workspace), bit for bit. Rows of a
    stack with keys that only some have (Θ, r)."""
    import mrrsim.sim.buffers as buffers

    config = load_experiment(PAPER, ["sim.duration=0.5", "sensor.noise_std_deg=0.01"])
    gathered = [r.trace for r in run_suite(config, progress=False)]
    monkeypatch.setattr(buffers, "_position", lambda value, workspaces: None)
    copied = [r.trace for r in run_suite(config, progress=False)]
    for a, b in zip(gathered, copied):
        assert a.controller.keys() == b.controller.keys() and "theta" in {k for t in gathered for k in t.controller}
        for key in a.controller:
            np.testing.assert_array_equal(a.controller[key], b.controller[key], err_msg=key)
        np.testing.assert_array_equal(a.q, b.q)


@pytest.mark.parametrize(
    "reference",
    [
        MultiSine(
            [[0.5, 0.3, -0.2], [0.1, 0.05, 0.2]], [[0.2, 0.4, 0.1], [1.5, 2.0, 0.7]], [[0, 1, 2], [0.5, 0, 1]], 0.1
        ),
        PointToPoint([0.0, 0.2, -0.1], [0.8, -0.5, 0.4], 0.6, t0=0.05),
    ],
    ids=["two-component multi-sine", "point-to-point"],
)
def test_the_controllers_own_work_agrees_with_the_oracle(reference):
    """The kernels' reference (a MultiSine in the kernel, any other reference handed in), filtered
    rate estimate and errors: three joints, two runs, the IT2 varying law with u_e, 80 ticks open
    loop on noisy angles; q_d, q̇_d, e, ė, q̇_est, u_e, Θ and τ within 1e-12 of the oracle's, which
    evaluates the reference in NumPy and the rate by its own backward difference."""
    law = _law([{"type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9, 1.5], "compensator": {}}] * 2, 3)
    controller = TrackingController(law, reference, PERIOD, lowpass(PERIOD, 8.0))
    rng = np.random.default_rng(4)
    q0 = reference(0.0)[0] + rng.normal(0, 0.01, (2, 3))
    controller.reset(q0)
    expected = oracle(law, 2, 3)
    rate = RateOracle(1.0 - np.exp(-2 * np.pi * 8.0 * PERIOD), PERIOD, q0, np.broadcast_to(reference(0.0)[1], q0.shape))
    for k in range(1, 80):
        q = reference(k * PERIOD)[0] + 0.02 * np.sin(0.3 * k + np.arange(3)) + rng.normal(0, 1e-4, (2, 3))
        q_d, qd_d = reference(k * PERIOD)
        qd_est = rate(q)
        e, e_dot = q_d - q, qd_d - qd_est
        tau, parts = expected(e, e_dot, PERIOD, JointState(q, qd_est, np.broadcast_to(qd_d, q.shape)))
        _agree(tau, controller.step(k * PERIOD, q), f"tau at tick {k}")
        own = {"q_d": q_d[None], "qd_d": qd_d[None], "e": e, "e_dot": e_dot, "qd_est": qd_est, **parts}
        for key in ("q_d", "qd_d", "e", "e_dot", "qd_est", "u_e", "theta"):
            _agree(own[key], controller.last[key], f"{key} at tick {k}")


@pytest.mark.parametrize("engine", ["tsk5", "km"])
def test_an_input_no_lower_set_covers_raises_the_coverage_error(engine):
    """Sets that leave e_n > 0.5 uncovered: the kernel raises the fuzzy core's CoverageError naming
    the batch index (run 1, joint 2) the oracle's rule base finds uncovered, under the minimum t-norm."""
    terms = [triangular(-1.0, -0.5, 0.0), triangular(-0.5, 0.0, 0.5), triangular(0.0, 0.25, 0.5)]
    base = macvicar_whelan_rule_base("t1", tnorm="minimum", terms=[terms, terms])
    params = {"m": 0.5, "n": 0.5} if engine == "tsk5" else {}
    law = FuzzyPD([base], engine, 150.0, 15.0, 10.0, 1.0, 1.0, params=params)
    controller = TrackingController(law, sine(0.0, 0.05, 2), PERIOD)
    controller.reset(np.zeros((2, 2)))
    controller.step(PERIOD, np.zeros((2, 2)))  # e = 0: covered
    uncovered = np.argwhere(
        base.firing(np.array([[[0.0, 0.0], [0.0, 0.0]], [[0.0, 0.0], [0.8, 0.0]]]))[..., 0, :].sum(-1) == 0
    )
    assert uncovered.tolist() == [[1, 1]]
    with pytest.raises(CoverageError, match=r"\(1, 1\)"):
        controller.step(2 * PERIOD, np.array([[0.0, 0.0], [0.0, -0.8]]))  # e_n = 0.8 on run 1, joint 2
