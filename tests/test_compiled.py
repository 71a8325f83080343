"""The compiled path (mrrsim.control.compiled, numba) against the NumPy laws it mirrors.

The oracle is the NumPy path, a separate implementation of every law: both run on the same
recorded inputs (e, ė and the joint state, from a noisy closed-loop run on the NumPy path) and
their torques and parts must agree within 1e-12 of each part's scale. The closed-loop suite on
the compiled path (the default) is held to the golden file by test_regression.py; a one-ulp
difference can flip an encoder count, so closed-loop runs are not compared bitwise.
"""

from __future__ import annotations

import numpy as np
import pytest

from custom_laws import Scaled
from mrrsim.config import load_experiment
from mrrsim.control import (
    CONTROLLERS,
    ControllerRow,
    FuzzyPD,
    JointState,
    MultiSine,
    PointToPoint,
    RateEstimator,
    Stack,
    TrackingController,
    sine,
)
from mrrsim.control.compiled import ENV, chosen_path, compile_tracking
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import runs
from mrrsim.fuzzy import ENGINES, CoverageError, macvicar_whelan_rule_base, triangular
from mrrsim.resources import configs_dir

PAPER = configs_dir() / "paper.yaml"
PERIOD = 0.01


@pytest.fixture(scope="module")
def recorded():
    """(e, ė, q_meas, q̇_est, q̇_d), each (ticks, 4, 2): two runs of each robot, 0.05° noise, 3 s, NumPy path."""
    config = load_experiment(
        PAPER,
        [
            "sim.duration=3",
            "sim.kernels=numpy",
            "sensor.noise_std_deg=0.05",
            "controllers=[{name: PD, type: pd}, {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}]",
            "baseline=PD",
        ],
    )
    traces = [r.trace for r in run_suite(config, progress=False)]
    return [np.stack([getattr(t, k) if k in ("q_meas", "qd_d") else t.controller[k] for t in traces], axis=1)
            for k in ("e", "e_dot", "q_meas", "qd_est", "qd_d")]  # fmt: skip


def _entries() -> dict[str, list[dict]]:
    """Controller rows (as YAML entries) of every kind the compiled path must match: every engine,
    adaptation law and robust modification, T1 and IT2 sets, F diagonal or full, the compensator."""
    fixed = [{"type": "fuzzy_fixed", "sets": "it2", "engine": e, "engine_params": {"q": 0.4} if "q" in ENGINES[e].params else {}}
             for e in ENGINES if e != "t1"]  # fmt: skip
    varying = {"type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9]}
    robust = [
        {"kind": "sigma", "sigma": 0.5},
        {"kind": "e_modification", "nu": 0.2},
        {"kind": "projection", "radius": 0.05},
        {"kind": "dead_zone", "width": [0.5, 0.8]},
    ]
    return {
        "pd": [{"type": "pd"}, {"type": "pd", "tuning": {"kp": [200.0, 100.0]}}],
        "fixed, every engine": fixed,
        "t1 engine": [{"type": "fuzzy_fixed", "sets": "t1", "engine": "t1"}],
        "varying, t1 and it2 sets": [varying, {**varying, "sets": "t1"}],
        "varying, each robust modification": [{**varying, "robust": r} for r in robust],
        "varying, every modification at once": [{**varying, "robust": robust}],
        "varying, shared and algebraic": [{**varying, "shared_theta": True}, {**varying, "law": "algebraic"}],
        "varying, non-uniform F": [{**varying, "tuning": {"adaptation_gain": np.linspace(5, 20, 18).tolist()}}],
        "varying, full F, sigma": _full_f,
        "compensator": [
            {**varying, "compensator": {}},
            {"type": "fuzzy_fixed", "sets": "it2", "compensator": {"robust": [robust[1], robust[2]]}},
            {"type": "fuzzy_fixed", "sets": "t1", "compensator": {"robust": {"kind": "dead_zone", "width": 0.01}}},
        ],
        "km with compensator": [{"type": "fuzzy_fixed", "sets": "it2", "engine": "km", "compensator": {"robust": robust[0]}}],
    }  # fmt: skip


def _full_f() -> FuzzyPD:
    """A varying law with a full (non-diagonal) positive definite F and σ-modification: no config makes one."""
    f = np.eye(18) * 10 + 0.5
    scales = {"e_scale": np.radians(2.0), "e_dot_scale": np.radians(10.0)}
    return FuzzyPD([macvicar_whelan_rule_base("it2")], "tsk5", 150.0, 15.0, 10.0, **scales,
                   params={"m": 0.45, "n": 0.55}, lam=[1.0, 1.9], adaptation="gradient", f=f, sigma=0.2)  # fmt: skip


def _law(entries: list[dict], n_joints: int = 2):
    """One law whose row b is entries[b] (each with the paper's tuning), as the loop builds it:
    controllers of one builder and stack key in one law, the rest stacked."""
    config = load_experiment(PAPER, [])
    rows = []
    for i, entry in enumerate(entries):
        cfg = CONTROLLERS[entry["type"]].config.model_validate({"name": f"c{i}", **entry})
        rows.append(ControllerRow(cfg, cfg.tuned(config.tuning)))
    groups: dict = {}
    for i, row in enumerate(rows):
        kind = CONTROLLERS[row.config.type]
        groups.setdefault((kind.build, kind.stack_key(row)), []).append(i)
    laws, start = [], 0
    for members in groups.values():
        kind = CONTROLLERS[rows[members[0]].config.type]
        laws.append((kind.build([rows[i] for i in members], n_joints), range(start, start + len(members))))
        start += len(members)
    return laws[0][0] if len(laws) == 1 else Stack(laws)


def _agree(numpy_value, compiled_value, what: str) -> None:
    """Within 1e-12 of the NumPy value's scale, NaN where NaN."""
    a, b = np.asarray(numpy_value), np.asarray(compiled_value)
    scale = np.nanmax(np.abs(a)) if np.any(np.isfinite(a)) else 0.0
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12 * scale, equal_nan=True, err_msg=what)


@pytest.mark.parametrize("kind", list(_entries()))
def test_compiled_law_agrees_with_numpy_on_recorded_inputs(kind, recorded):
    """Every row of every law kind, four recorded runs per row (so each row's parameters broadcast
    over several runs as the loop batches them), 300 ticks of adaptation: τ and every part."""
    entries = _entries()[kind]
    rows = len(entries) if isinstance(entries, list) else 1
    e, e_dot, q, qd, qd_d = (np.concatenate([v] * rows, axis=1) for v in recorded)
    batch = e.shape[1]
    make = (lambda: _law(entries * 4)) if isinstance(entries, list) else entries
    reference, numpy_law, compiled_law = sine(np.pi / 2, 0.05, 2), make(), make()
    for law in (numpy_law, compiled_law):
        law.reset(batch, 2)
    rate = RateEstimator(PERIOD)
    rate.reset(q[0])
    compiled = compile_tracking(compiled_law, reference, rate, q[0])
    assert compiled is not None, f"{kind} does not compile"
    reads = getattr(numpy_law, "reads_state", False)
    for k in range(e.shape[0]):
        state = JointState(q[k], qd[k], qd_d[k])
        tau, parts = numpy_law(e[k], e_dot[k], PERIOD, state=state) if reads else numpy_law(e[k], e_dot[k], PERIOD)
        tau_c, parts_c = compiled.call(e[k], e_dot[k], state)
        _agree(tau, tau_c, f"tau at tick {k}")
        assert list(parts_c) == list(parts)
        for key in parts:
            _agree(parts[key], parts_c[key], f"{key} at tick {k}")


def test_state_lives_in_the_workspace_and_reset_restores_it():
    """On the compiled path FuzzyPD.theta and RBFCompensator.weights are views of the workspace,
    current after every tick, and a reset starts the adaptation again from Θ₀ and Ŵ₀ = 0."""
    law = _law([{"type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "compensator": {}}])
    controller = TrackingController(law, sine(np.pi / 2, 0.05, 2), PERIOD)
    theta0 = law.theta0.copy()
    for _ in range(2):
        controller.reset([0.01, -0.02])
        assert controller.compiled is not None
        np.testing.assert_array_equal(law.theta[0, 0], theta0[0])
        assert not law.compensator.weights.any()
        for k in range(1, 50):
            controller.step(k * PERIOD, [0.02 * np.sin(0.1 * k), 0.01])
        assert not np.array_equal(law.theta[0, 0], theta0[0]) and law.compensator.weights.any()
        np.testing.assert_array_equal(controller.last["theta"], law.theta)


def test_the_environment_variable_and_the_config_select_the_path(monkeypatch):
    """MRRSIM_KERNELS overrides sim.kernels (or a controller's kernels) both ways; a bad value is an error."""
    config = load_experiment(PAPER, ["sim.kernels=numpy"])
    monkeypatch.delenv(ENV, raising=False)
    assert chosen_path("numba") == "numba" and chosen_path("numpy") == "numpy"
    controller = runs([(config, [0])], 2)[0].run.controller
    q0 = np.zeros((len(config.controllers), 2))
    controller.reset(q0)
    assert controller.compiled is None
    monkeypatch.setenv(ENV, "numba")
    controller.reset(q0)
    assert controller.compiled is not None
    monkeypatch.setenv(ENV, "numpy")
    law = _law([{"type": "pd"}])
    tracking = TrackingController(law, sine(0.1, 0.05, 2), PERIOD, kernels="numba")
    tracking.reset([0.0, 0.0])
    assert tracking.compiled is None
    monkeypatch.setenv(ENV, "cuda")
    with pytest.raises(ValueError, match=r"MRRSIM_KERNELS must be one of \('numba', 'numpy'\), got 'cuda'"):
        tracking.reset([0.0, 0.0])
    monkeypatch.delenv(ENV)
    with pytest.raises(ValueError, match=r"kernels must be one of"):
        TrackingController(law, sine(0.1, 0.05, 2), PERIOD, kernels="fortran")


def test_a_law_without_a_compiler_runs_on_numpy_alone_or_in_a_stack():
    """A user's law (no entry in COMPILERS), alone or stacked with a PD law, runs the NumPy path:
    τ by hand, τ = gain·(e + 0.1ė) and the PD rows' Kp·e + Kd·ė."""
    reference = sine(0.2, 0.5, 2)
    pd = _law([{"type": "pd"}])
    for law, rows in ((Scaled(3.0), 1), (Stack([(Scaled(3.0), [0]), (pd, [1])]), 2)):
        controller = TrackingController(law, reference, PERIOD)
        q0 = np.zeros((rows, 2))
        controller.reset(q0)
        assert controller.compiled is None
        q = np.full((rows, 2), 0.01)
        tau = controller.step(PERIOD, q)
        q_d, qd_d = reference(PERIOD)
        e, e_dot = q_d - q, qd_d - reference(0.0)[1]  # the first tick's rate: the reference's at reset
        np.testing.assert_allclose(tau[0], 3.0 * (e[0] + 0.1 * e_dot[0]), rtol=1e-14)
        if rows == 2:
            np.testing.assert_allclose(tau[1], 150.0 * e[1] + 15.0 * e_dot[1], rtol=1e-14)  # the paper's Kp, Kd


@pytest.mark.parametrize("name", sorted(set(CONTROLLERS) & {"pd", "fuzzy_fixed", "fuzzy_varying"}))
def test_every_shipped_controller_type_compiles_its_example(name):
    """Contract over mrrsim's controller types: each example entry's law compiles, and its closed
    loop (parallel robot, 2 s) on the compiled path tracks within 1e-6 deg² of the NumPy path's MSE."""
    example = dict(CONTROLLERS[name].config.example)
    overrides = ["sim.duration=2", "robots=[parallel]", f"controllers=[{example}]", f"baseline={example['name']}"]
    mse = {}
    for path in ("numba", "numpy"):
        config = load_experiment(PAPER, [*overrides, f"sim.kernels={path}"])
        controller = runs([(config, [0])], 2)[0].run.controller
        controller.reset([0.0, 0.0])
        assert (controller.compiled is not None) == (path == "numba")
        mse[path] = run_suite(config, progress=False)[0].metrics.mse_deg2
    np.testing.assert_allclose(mse["numba"], mse["numpy"], rtol=0, atol=1e-6)


def test_the_record_gathered_from_the_workspaces_equals_the_record_copied_series_by_series(monkeypatch):
    """The loop's record of a compiled controller's series, by one gather per workspace, equals
    the series-by-series copy it replaces (forced by finding no series in a workspace), bit for
    bit: both runs are on the compiled path. Rows of a stack with keys that only some have (Θ, r)."""
    import mrrsim.sim.buffers as buffers

    overrides = ["sim.duration=0.5", "sensor.noise_std_deg=0.01"]
    config = load_experiment(PAPER, overrides)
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
def test_the_controllers_own_work_agrees_with_numpy(reference):
    """The kernels' reference (a MultiSine in the kernel, any other reference handed in), filtered
    rate estimate and errors: three joints, two runs, the IT2 varying law with u_e, 80 ticks open loop
    on noisy angles; q_d, q̇_d, e, ė, q̇_est and τ within 1e-12 of the NumPy path's."""
    law = {path: _law([{"type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9, 1.5], "compensator": {}}] * 2, 3)
           for path in ("numba", "numpy")}  # fmt: skip
    controllers = {p: TrackingController(law[p], reference, PERIOD, rate_cutoff_hz=8.0, kernels=p) for p in law}
    rng = np.random.default_rng(4)
    q0 = reference(0.0)[0] + rng.normal(0, 0.01, (2, 3))
    for c in controllers.values():
        c.reset(q0)
    assert controllers["numba"].compiled is not None and controllers["numpy"].compiled is None
    for k in range(1, 80):
        q = reference(k * PERIOD)[0] + 0.02 * np.sin(0.3 * k + np.arange(3)) + rng.normal(0, 1e-4, (2, 3))
        taus = {p: c.step(k * PERIOD, q) for p, c in controllers.items()}
        _agree(taus["numpy"], taus["numba"], f"tau at tick {k}")
        for key in ("q_d", "qd_d", "e", "e_dot", "qd_est", "u_e", "theta"):
            _agree(controllers["numpy"].last[key], controllers["numba"].last[key], f"{key} at tick {k}")


@pytest.mark.parametrize("engine", ["tsk5", "km"])
def test_an_input_no_lower_set_covers_raises_the_numpy_paths_coverage_error(engine):
    """Sets that leave e_n > 0.5 uncovered: both paths raise CoverageError naming the same batch
    index (run 1, joint 2), and the minimum t-norm takes the same path."""
    terms = [triangular(-1.0, -0.5, 0.0), triangular(-0.5, 0.0, 0.5), triangular(0.0, 0.25, 0.5)]
    base = macvicar_whelan_rule_base("t1", tnorm="minimum", terms=[terms, terms])
    messages = {}
    for path in ("numba", "numpy"):
        params = {"m": 0.5, "n": 0.5} if engine == "tsk5" else {}
        law = FuzzyPD([base], engine, 150.0, 15.0, 10.0, 1.0, 1.0, params=params)
        controller = TrackingController(law, sine(0.0, 0.05, 2), PERIOD, kernels=path)
        controller.reset(np.zeros((2, 2)))
        controller.step(PERIOD, np.zeros((2, 2)))  # e = 0: covered
        with pytest.raises(CoverageError) as caught:
            controller.step(2 * PERIOD, np.array([[0.0, 0.0], [0.0, -0.8]]))  # e_n = 0.8 on run 1, joint 2
        messages[path] = str(caught.value)
    assert messages["numba"] == messages["numpy"] and "(1, 1)" in messages["numba"]
