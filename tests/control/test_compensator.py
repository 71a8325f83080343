"""The compensator u_e of (4.22)–(4.34): MuJoCo's Coriolis term against its mass matrix, the RBF
basis's least-squares fit along a simulated run against a bound fixed beforehand, the law's
steps by hand, its rows against separate laws, and the config around it."""

from __future__ import annotations

import json
import math

import mujoco
import numpy as np
import pytest
from mcap.reader import make_reader
from pydantic import ValidationError

from mrrsim.config import load_experiment, standard_robot
from mrrsim.control import FuzzyPD, JointState, TrackingController, VaryingFuzzyController
from mrrsim.control.compensator import CompensatorConfig, RBFBasis, RBFCompensator
from mrrsim.control.rate import lowpass
from mrrsim.control.schema import Sensing, TuningConfig
from mrrsim.experiment import run
from mrrsim.experiment.build import control_law, reference
from mrrsim.fuzzy import macvicar_whelan_rule_base
from mrrsim.experiment.coriolis_fit import fit_compensator
from mrrsim.experiment.recording import recording_stem
from mrrsim.experiment.report import redraw_figures
from mrrsim.resources import configs_dir
from mrrsim.robot import build
from mrrsim.robot.coriolis import coriolis

#: The bound on ε_N / max ‖f₂‖ of the default basis (8 centres per configuration joint) along a
#: simulated run, fixed before it was measured: 1 %.
EPSILON_BOUND = 0.01

ROBOTS = ("parallel", "perpendicular", "three_joint")


def _christoffel(model, q, a, b, h=1e-5):
    """Σᵢⱼ cᵢⱼₖ(q)aᵢbⱼ with cᵢⱼₖ = ½(∂ᵢM_kj + ∂ⱼM_ki − ∂ₖM_ij), ∂M by central differences of
    mj_fullM: the Coriolis matrix from the mass matrix alone, without qfrc_bias."""
    n = model.nv
    data, full = mujoco.MjData(model), np.zeros((n, n))

    def mass(x):
        data.qpos[:] = x
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, full)
        return full.copy()

    dm = np.array(
        [(mass(q + h * np.eye(n)[i]) - mass(q - h * np.eye(n)[i])) / (2 * h) for i in range(n)]
    )  # dm[i] = ∂M/∂qᵢ
    c = 0.5 * (np.einsum("ikj->ijk", dm) + np.einsum("jki->ijk", dm) - np.einsum("kij->ijk", dm))
    return np.einsum("ijk,i,j->k", c, a, b)


@pytest.mark.parametrize("name", ROBOTS)
def test_coriolis_is_the_christoffel_form_of_mujocos_mass_matrix(name):
    model = build(standard_robot(name))[0]
    n = model.nv
    rng = np.random.default_rng(3)
    q, a, b = rng.uniform(-np.pi, np.pi, (5, n)), rng.normal(size=(5, n)), rng.normal(size=(5, n))
    gravity = model.opt.gravity.copy()
    got = coriolis(model, q, a, b)
    want = np.array([_christoffel(model, *x) for x in zip(q, a, b)])
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-7 * np.abs(want).max())
    np.testing.assert_array_equal(model.opt.gravity, gravity)  # restored
    # with gravity on, qfrc_bias(q, v) − qfrc_bias(q, 0) is V_m(q, v)v
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = q[0], 0.0
    mujoco.mj_forward(model, data)
    rest = data.qfrc_bias.copy()
    data.qvel[:] = a[0]
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(coriolis(model, q[0], a[0], a[0])[0], data.qfrc_bias - rest, rtol=1e-9, atol=1e-12)


def test_basis_features_by_hand():
    basis = RBFBasis(2, centres=4)
    q, qd, w = np.array([0.3, 1.0]), np.array([2.0, -1.0]), np.array([0.5, 3.0])
    sigma = math.pi / 2
    phi = [math.exp(-(1 - math.cos(1.0 - c)) / sigma**2) for c in (0.0, math.pi / 2, math.pi, 3 * math.pi / 2)]
    s = [2.0 * 0.5, 2.0 * 3.0 + (-1.0) * 0.5, -1.0 * 3.0]  # q̇₁w₁, q̇₁w₂ + q̇₂w₁, q̇₂w₂
    np.testing.assert_allclose(basis.features(q, qd, w, sigma), np.outer(phi, s).ravel(), rtol=1e-12)
    assert basis.size == 12 and RBFBasis(3, 8).size == 64 * 6 and RBFBasis(1).size == 1


def _running(comp: RBFCompensator, batch: int, n_joints: int):
    """u_e(e, ė, state, dt) of ``comp`` as it runs: inside the kernel of a fuzzy-PD law whose own
    terms are zero (Kp = Kd = K_u = 0), reset for ``batch`` rows; the compensator's Ŵ is then live."""
    law = FuzzyPD([macvicar_whelan_rule_base("t1")], "t1", 0.0, 0.0, 0.0, 1.0, 1.0, compensator=comp)
    law.reset(batch, n_joints)
    return lambda e, e_dot, state, dt: law(e, e_dot, dt, state=state)[1]["u_e"].copy()


def test_law_steps_by_hand():
    """One joint: ψ = q̇w (one constant Gaussian). Ŵ₁ = Tγψr, then Ŵ₂ = Ŵ₁ + Tγ(ψr − ν|r|Ŵ₁)."""
    gamma, lam, nu, dt = 0.5, 2.0, 0.3, 0.01
    law = _running(RBFCompensator(RBFBasis(1), gain=gamma, lam=lam, nu=nu), 1, 1)
    e, e_dot, qd, qd_d = 0.1, 0.2, 1.5, 1.7
    state = JointState(np.zeros((1, 1)), np.array([[qd]]), np.array([[qd_d]]))
    psi, r = qd * (qd_d + lam * e), e_dot + lam * e
    w1 = dt * gamma * psi * r
    assert law(np.array([[e]]), np.array([[e_dot]]), state, dt)[0, 0] == pytest.approx(psi * w1, rel=1e-12)
    w2 = w1 + dt * gamma * (psi * r - nu * abs(r) * w1)
    assert law(np.array([[e]]), np.array([[e_dot]]), state, dt)[0, 0] == pytest.approx(psi * w2, rel=1e-12)


def test_dead_zone_and_projection():
    state = JointState(np.zeros((1, 2)), np.ones((1, 2)), np.ones((1, 2)))
    quiet = RBFCompensator(RBFBasis(2, 4), gain=1.0, lam=0.0, dead_zone=0.5)
    _running(quiet, 1, 2)(np.zeros((1, 2)), np.full((1, 2), 0.4), state, 0.01)  # |r| = 0.4 ≤ δ
    assert not quiet.weights.any()
    ball = RBFCompensator(RBFBasis(2, 4), gain=100.0, lam=0.0, radius=0.25)
    step = _running(ball, 1, 2)
    for _ in range(20):
        step(np.zeros((1, 2)), np.ones((1, 2)), state, 0.01)
    assert np.linalg.norm(ball.weights) == pytest.approx(0.25)


def test_rows_are_separate_compensators():
    rng = np.random.default_rng(5)
    basis = RBFBasis(2, 6)
    gains, lams, widths = [0.1, 0.4, 1.0], [[1.0, 2.0], [5.0, 5.0], [0.0, 3.0]], [0.5, 1.0, 1.5]
    rows = RBFCompensator(basis, gains, np.array(lams), widths, nu=[0.0, 0.1, 0.2])
    alone = [
        RBFCompensator(basis, g, np.array(lam), w, nu=nu) for g, lam, w, nu in zip(gains, lams, widths, [0, 0.1, 0.2])
    ]
    together_step = _running(rows, 3, 2)
    alone_steps = [_running(law, 1, 2) for law in alone]
    for _ in range(5):
        e, e_dot = rng.normal(size=(3, 2)), rng.normal(size=(3, 2))
        state = JointState(*rng.normal(size=(3, 3, 2)))
        together = together_step(e, e_dot, state, 0.01)
        for b, step in enumerate(alone_steps):
            np.testing.assert_allclose(
                together[b], step(e[b : b + 1], e_dot[b : b + 1], state.rows(slice(b, b + 1)), 0.01)[0], rtol=1e-12
            )


def test_basis_fits_f2_along_a_simulated_run_below_the_bound():
    """(a) of the issue: f₂ = V_m(q, q̇)(q̇_d + Λe) from MuJoCo along the PD's run at 0.2 Hz, where it
    is not small (max 8–17 N·m), fitted offline by least squares. 2 centres per joint do not reach
    the bound, so the bound separates a basis that covers q₂ … q_J from one that does not."""
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        [
            "robots=[parallel, perpendicular, three_joint]",
            "sim.duration=10",
            "reference.frequency_hz=0.2",
            "controllers=[{name: PD, type: pd}]",
        ],
    )
    fits = fit_compensator(config)
    assert [f.robot for f in fits] == ["parallel", "perpendicular", "three_joint"]
    for fit in fits:
        assert fit.samples == 1000 and fit.f2_max > 5.0
        assert fit.relative < EPSILON_BOUND, fit
    few = fit_compensator(
        load_experiment(
            configs_dir() / "paper_handtuned.yaml",
            [
                "robots=[perpendicular]",
                "sim.duration=10",
                "reference.frequency_hz=0.2",
                "controllers=[{name: PD, type: pd}, {name: F, type: fuzzy_fixed, sets: it2, compensator: {centres: 2}}]",
            ],
        )
    )
    assert few[0].relative > EPSILON_BOUND


def test_compensator_config_errors_and_defaults():
    tuning = TuningConfig(kp=[150.0, 120.0], kd=15.0, fuzzy_gain=10.0, e_range_deg=2.0, e_dot_range_deg_s=10.0)
    default = CompensatorConfig()
    np.testing.assert_allclose(default.lam(tuning, 2, "c"), [10.0, 8.0])  # Kp/Kd
    with pytest.raises(ValueError, match=r"c.lambda_si has 3 values for a robot with 2 joints"):
        CompensatorConfig(lambda_si=[1.0, 2.0, 3.0]).lam(tuning, 2, "c")
    with pytest.raises(ValidationError, match="centres"):
        CompensatorConfig(centres=0)
    with pytest.raises(ValidationError, match="gain"):
        CompensatorConfig(gain=-1.0)
    with pytest.raises(ValidationError, match="each modification at most once"):
        CompensatorConfig(robust=[{"kind": "sigma", "sigma": 1.0}, {"kind": "sigma", "sigma": 2.0}])
    with pytest.raises(ValueError, match="a compensator of 3 rows cannot run a batch of 2"):
        _running(RBFCompensator(RBFBasis(2), gain=[0.1, 0.2, 0.3], lam=1.0), 2, 2)
    entry = VaryingFuzzyController.model_validate(
        {
            "name": "V",
            "type": "fuzzy_varying",
            "sets": "it2",
            "lambda": 1.0,
            "compensator": {"robust": {"kind": "dead_zone"}},
        }
    )
    noise, counts, period, cutoff = math.radians(0.01), 409600, 0.01, 10.0
    sized = entry.sensed(Sensing(noise, 2 * math.pi / counts, lowpass(period, cutoff)), tuning, 2).compensator.robust
    # r = ė + Λe in SI through the filtered difference, by hand (robust.noise_band's formula, scales 1):
    variance = noise**2 + (2 * math.pi / counts) ** 2 / 12
    alpha = 1 - math.exp(-2 * math.pi * cutoff * period)
    want = [
        3 * math.sqrt(variance * ((alpha / period + lam) ** 2 + alpha**3 / ((2 - alpha) * period**2)))
        for lam in (10, 8)
    ]
    np.testing.assert_allclose(sized.width, want, rtol=1e-12)


def test_compensator_lowers_the_error_where_coriolis_is_large_and_is_recorded(tmp_path):
    """At 0.2 Hz on the perpendicular robot, V_m(q̇_d + Λe) reaches 12 N·m: the fixed IT2 controller
    with u_e tracks joint 2 with less than half the MSE of the same controller without it. The
    recorded /control holds u_e as the trace has it, τ = u_PD + u_Fuzzy + u_e, and the effort figure
    that draws u_e is drawn again the same from the recordings alone."""
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        [
            "robots=[perpendicular]",
            "sim.duration=20",
            "reference.frequency_hz=0.2",
            "record.sinks=[mcap]",
            "controllers=[{name: PD, type: pd}, {name: IT2, type: fuzzy_fixed, sets: it2}, "
            "{name: IT2 u_e, type: fuzzy_fixed, sets: it2, compensator: {}}]",
        ],
    )
    outcome = run(config, logs=tmp_path, figures=True, progress=False)
    by_name = {r.controller: r for r in outcome.results}
    plain, compensated = by_name["IT2"].metrics.mse_deg2, by_name["IT2 u_e"].metrics.mse_deg2
    assert compensated[1] < 0.5 * plain[1], (plain, compensated)
    trace = by_name["IT2 u_e"].trace
    parts = trace.controller
    np.testing.assert_allclose(trace.tau_cmd, parts["u_pd"] + parts["u_fuzzy"] + parts["u_e"], rtol=1e-12)
    assert "u_e" not in by_name["IT2"].trace.controller
    path = f"{recording_stem(outcome.directory, 'perpendicular', 'IT2 u_e')}.mcap"
    with open(path, "rb") as f:
        control = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=["/control"])]
    np.testing.assert_array_equal(np.array([m["u_e"] for m in control]), parts["u_e"])
    layout = json.loads((outcome.directory / "foxglove_layout.json").read_text())
    assert any(p["value"] == "/control.u_e[1]" for v in layout["configById"].values() for p in v.get("paths", []))
    effort = "effort_perpendicular_joint2_it2.png"
    redraw_figures(sorted(outcome.directory.glob("*.mcap")), tmp_path / "again")  # mrrsim plot: u_e read back
    assert (tmp_path / "again" / effort).read_bytes() == (outcome.directory / effort).read_bytes()


def test_tracking_controller_hands_the_state_to_a_compensated_law():
    """The law sees the measured q, the estimated q̇ and the reference's q̇_d: one tick by hand."""
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["robots=[parallel]"])
    entry = VaryingFuzzyController.model_validate(
        {"name": "V", "type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "compensator": {"gain": 2.0}}
    )
    law = control_law(entry, config, 2)
    assert law.reads_state
    ref = reference(config.reference, 2)
    controller = TrackingController(law, ref, 0.01)
    q0 = ref(0.0)[0]
    controller.reset(q0)
    q1 = q0 + np.array([0.01, -0.02])
    controller.step(0.01, q1)
    qd_est = controller.own["qd_est"][0]  # the rate estimate's own value (tested in test_control)
    q_d, qd_d = ref(0.01)
    e, e_dot = q_d - q1, qd_d - qd_est
    w = qd_d + 10.0 * e  # Λ_SI = Kp/Kd = 150/15
    sigma = 2 * math.pi / 8
    phi = [math.exp(-(1 - math.cos(q1[1] - c * sigma)) / sigma**2) for c in range(8)]
    psi = np.outer(phi, [qd_est[0] * w[0], qd_est[0] * w[1] + qd_est[1] * w[0], qd_est[1] * w[1]]).ravel()
    lam = 10.0
    weights = 0.01 * 2.0 * psi[:, None] * (e_dot + lam * e)[None, :]  # Ŵ₀ = 0: the leak is zero on the first step
    np.testing.assert_allclose(controller.parts["u_e"][0], psi @ weights, rtol=1e-10)


def test_a_tuner_can_vary_the_compensator():
    """compensator.gain and compensator.robust.nu are numbers of the entry, so a study's space reaches them."""
    from mrrsim.config.tune import TunedController
    from mrrsim.tune.space import resolve_space

    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        ["controllers=[{name: PD, type: pd}, {name: IT2, type: fuzzy_fixed, sets: it2, compensator: {}}]"],
    )
    tuned = TunedController(
        name="IT2",
        space=[
            {"key": "compensator.gain", "low": 0.01, "high": 1.0, "scale": "log"},
            {"key": "compensator.robust.nu", "low": 0.0, "high": 1.0},
        ],
    )
    space = resolve_space(tuned, config, 2)
    assert space.start == {"compensator.gain": 0.1, "compensator.robust.nu": 0.1}
    candidate = config.controllers[1].model_validate(
        space.candidate({"compensator.gain": 0.3, "compensator.robust.nu": 0.5})
    )
    assert candidate.compensator.gain == 0.3 and candidate.compensator.robust.nu == 0.5
