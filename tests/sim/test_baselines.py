"""The joint-space baselines against closed forms and hand calculations, and their model terms
against a hand-written 2-link formula and mj_inverse through a separate MjData.

A closed form holds only where nothing else acts, so each test says its conditions: a plant with
friction removed (where friction is not the point), the true state (tests/oracles/true_state.py:
no encoder quantisation, noise or delay), and a control period short beside the error dynamics
(1 ms against time constants of 30 ms and more), the plant stepped at 0.2 ms.
"""

from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
import pytest
from oracles.true_state import law_of, true_state_loop, without_friction

from mrrsim.control import kernels as ck
from mrrsim.control import MultiSine, PointToPoint, Reference, TrackingController, sine
from mrrsim.experiment.build import robot_model
from mrrsim.robot import RobotReadout
from mrrsim.sim.model_terms import ModelTerms

PERIOD = 1e-3
LIMIT = 80.0  # N·m, the thesis plant's torque limit (ctrlrange ±0.8 × gear 100), which MuJoCo enforces


def _plant(name: str, friction: bool = False) -> mujoco.MjModel:
    """The thesis's plant (configs/robots/thesis_plant_<name>.yaml), stepped at 0.2 ms."""
    model = copy.copy(robot_model(f"thesis_plant_{name}"))
    model.opt.timestep = 2e-4
    return model if friction else without_friction(model)


class Held(Reference):
    """q_d = q* held, q̇_d = q̈_d = 0."""

    def __init__(self, q) -> None:
        self.q, self.n_joints = np.asarray(q, dtype=float), len(q)

    def __call__(self, t):
        return self.q.copy(), np.zeros_like(self.q)

    def acceleration(self, t):
        return np.zeros_like(self.q)


class Ramp(Held):
    """q_d = q₀ + v·t, q̇_d = v, q̈_d = 0."""

    def __init__(self, q0, v) -> None:
        super().__init__(q0)
        self.v = np.asarray(v, dtype=float)

    def __call__(self, t):
        return self.q + self.v * t, self.v.copy()


# ---- the references' acceleration --------------------------------------------------------------


def _sine_closed_form(t):
    """q̈_d of 0.3 sin(2π·0.5t + 0.2) + 0.1 sin(2π·2t), −Σ A(2πf)² sin(2πft + φ), by hand."""
    return -(0.3 * (2 * np.pi * 0.5) ** 2 * np.sin(2 * np.pi * 0.5 * t + 0.2) + 0.1 * (4 * np.pi) ** 2 * np.sin(4 * np.pi * t))


def _minimum_jerk_closed_form(t):
    """q̈_d of the minimum-jerk move 0 → 0.8 rad over 1.5 s from t = 0.2: 0.8·60s(1−s)(1−2s)/1.5², by hand."""
    s = np.clip((t - 0.2) / 1.5, 0, 1)
    return 0.8 * 60 * s * (1 - s) * (1 - 2 * s) / 1.5**2


REFERENCES = {
    "multi-sine": (MultiSine([[0.3, 0.3], [0.1, 0.1]], [[0.5], [2.0]], [[0.2], [0.0]], 0.05), _sine_closed_form),
    "minimum jerk": (PointToPoint([0.0, 0.0], [0.8, 0.8], 1.5, t0=0.2), _minimum_jerk_closed_form),
}


@pytest.mark.parametrize("name", list(REFERENCES))
def test_every_reference_s_acceleration_is_its_closed_form_in_numpy_and_in_the_kernel(name):
    """q̈_d in NumPy (``acceleration``) and as the kernel writes it (``qdd_d`` of the controller's
    floats after a tick of a computed-torque law, which reads it: the MultiSine computed in the
    kernel, the minimum-jerk move handed in) against the closed form, and against a central
    difference of q̇_d; the sine, a MultiSine of one component, likewise."""
    reference, closed = REFERENCES[name]
    t = np.linspace(0.0, 2.0, 41)
    np.testing.assert_allclose(reference.acceleration(t), np.stack([closed(t)] * 2, 1), rtol=1e-12, atol=1e-12)
    h = 1e-6
    inside = (t > 0.2 + 1e-3) & (t < 1.7 - 1e-3) if name == "minimum jerk" else slice(None)
    central = (reference(t + h)[1] - reference(t - h)[1])[:, 0] / (2 * h)
    np.testing.assert_allclose(central[inside], closed(t)[inside], rtol=1e-6, atol=1e-6)
    controller = TrackingController(law_of({"type": "computed_torque", "bandwidth_hz": 1.0}), reference, PERIOD)
    controller.reset(np.zeros(2))
    runner = controller.runner
    controller.supply(ModelTerms([_plant("parallel")], runner.model_rows, runner.terms, runner.needs))
    for tk in t:
        controller.step(tk, np.zeros(2))
        at = runner.tracking_layout[ck.QDD_D]
        np.testing.assert_allclose(runner.tracking[at : at + 2], closed(tk), rtol=1e-12, atol=1e-12)
    one = sine(0.4, 0.25, 2)
    np.testing.assert_allclose(one.acceleration(0.7), -0.4 * (np.pi / 2) ** 2 * np.sin(np.pi / 2 * 0.7), rtol=1e-14)


# ---- the model terms -----------------------------------------------------------------------------


def _rigid_groups(model: mujoco.MjModel):
    """Per joint of the parallel robot, the bodies it moves and not the next joint: (mass, the
    group's centre of mass (x, y) and I_zz about it at q = 0, the joint's anchor (x, y)), from the
    model's bodies at q = 0 (positions and inertias only: the dynamics below are by hand)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    readout = RobotReadout.from_model(model)
    joints = [int(model.dof_jntid[d]) for d in readout.dof_adr]
    moved_by = []
    for body in range(model.nbody):
        chain, b = set(), body
        while b > 0:
            chain |= {j for j in range(model.njnt) if model.jnt_bodyid[j] == b}
            b = model.body_parentid[b]
        moved_by.append(chain)
    groups = []
    for k, joint in enumerate(joints):
        bodies = [b for b in range(model.nbody) if joint in moved_by[b] and not any(j in moved_by[b] for j in joints[k + 1 :])]
        mass = sum(model.body_mass[b] for b in bodies)
        com = sum(model.body_mass[b] * data.xipos[b] for b in bodies) / mass
        izz = 0.0
        for b in bodies:
            rotation = data.ximat[b].reshape(3, 3)
            inertia = rotation @ np.diag(model.body_inertia[b]) @ rotation.T
            d = data.xipos[b] - com
            izz += inertia[2, 2] + model.body_mass[b] * (d[0] ** 2 + d[1] ** 2)
        groups.append((mass, com[:2], izz, data.xanchor[joint][:2]))
    return groups


def _two_link(model: mujoco.MjModel, q, qd):
    """M(q) and c(q, q̇) of a planar 2-link arm with vertical axes, by hand: link k of mass m_k, its
    centre of mass c_k (from its joint, in its own frame), inertia I_k about it; joint 2 at p from
    joint 1; β(q₂) = m₂·p·R(q₂)c₂: M₁₁ = I₁ + m₁|c₁|² + I₂ + m₂|p + R c₂|² + a₁, M₁₂ = I₂ + m₂(|c₂|² + β/m₂),
    M₂₂ = I₂ + m₂|c₂|² + a₂; c₁ = β'(2q̇₁q̇₂ + q̇₂²), c₂ = −β'q̇₁² (a_k the joint's armature and its
    motor rotor's, reflected through the gear: actuator_armature·gear²)."""
    (m1, com1, i1, o1), (m2, com2, i2, o2) = _rigid_groups(model)
    c1, p, c2 = com1 - o1, o2 - o1, com2 - o2
    rot = lambda a: np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])  # noqa: E731
    drot = lambda a: np.array([[-np.sin(a), -np.cos(a)], [np.cos(a), -np.sin(a)]])  # noqa: E731
    readout = RobotReadout.from_model(model)
    gear = np.asarray(readout.gear, dtype=float)
    arm = model.dof_armature[readout.dof_adr] + model.actuator_armature[readout.actuator_ids] * gear**2
    r2 = rot(q[1]) @ c2
    beta, beta_prime = m2 * p @ r2, m2 * p @ (drot(q[1]) @ c2)
    m11 = i1 + m1 * c1 @ c1 + i2 + m2 * (p + r2) @ (p + r2) + arm[0]
    m12 = i2 + m2 * c2 @ c2 + beta
    m22 = i2 + m2 * c2 @ c2 + arm[1]
    coriolis = np.array([beta_prime * (2 * qd[0] * qd[1] + qd[1] ** 2), -beta_prime * qd[0] ** 2])
    return np.array([[m11, m12], [m12, m22]]), coriolis


def _terms(model, q, qd):
    """mrrsim's model terms (mrrsim.sim.model_terms) for rows of (q, q̇)."""
    rows = len(q)
    terms = {"gravity": np.zeros((rows, 2)), "bias": np.zeros((rows, 2)), "mass": np.zeros((rows, 2, 2)),
             "friction": np.zeros((rows, 2, 2))}  # fmt: skip
    ModelTerms([model] * rows, np.arange(rows), terms, frozenset(terms))(q, qd)
    return terms


def test_the_model_terms_are_the_two_link_formula_and_mj_inverse():
    """On the parallel robot (vertical axes: g = 0) at 20 random states: M and c + g within 1e-10 of
    the hand-written 2-link formula, whose inertias come from the model's bodies at q = 0; on both
    robots, M·a + c + g equals MuJoCo's inverse dynamics (mj_inverse through a separate MjData, on
    the model without friction or damping, whose passive and constraint forces are then zero)."""
    rng = np.random.default_rng(0)
    q, qd, a = rng.uniform(-2.5, 2.5, (20, 2)), rng.uniform(-2, 2, (20, 2)), rng.uniform(-5, 5, (20, 2))  # inside the ±170° limits
    parallel = _plant("parallel")
    terms = _terms(parallel, q, qd)
    for k in range(20):
        mass, coriolis = _two_link(parallel, q[k], qd[k])
        np.testing.assert_allclose(terms["mass"][k], mass, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(terms["bias"][k], coriolis, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(terms["gravity"][k], 0.0, atol=1e-9)
    assert np.ptp(terms["mass"][:, 0, 0]) > 0.1 and np.abs(terms["bias"]).max() > 1.0  # q₂ and q̇ acted
    for name in ("parallel", "perpendicular"):
        model = _plant(name)
        terms, data = _terms(model, q, qd), mujoco.MjData(model)
        for k in range(20):
            data.qpos[:], data.qvel[:], data.qacc[:] = q[k], qd[k], a[k]
            mujoco.mj_inverse(model, data)
            ours = terms["mass"][k] @ a[k] + terms["bias"][k]
            np.testing.assert_allclose(ours, data.qfrc_inverse, rtol=1e-10, atol=1e-9)
    assert np.abs(terms["gravity"][:, 1]).max() > 10.0  # the perpendicular robot's joint 2 carries gravity


# ---- the laws' closed forms ------------------------------------------------------------------------


def test_computed_torque_on_the_exact_model_gives_the_error_its_closed_form():
    """τ = M(q̈_d + Kd·ė + Kp·e) + c + g on the exact frictionless model and the true state: from
    e(0) = e₀, ė(0) = 0 the error follows ë + 2ωė + ω²e = 0, e(t) = e₀(1 + ωt)e^{−ωt} (ζ = 1,
    f_n = 2 Hz), on both joints of the perpendicular robot while it tracks a sine. The command is
    held over T = 1 ms, which delays it by T/2 on average: the bound is ω·T·|e₀|."""
    plant, reference = _plant("perpendicular"), sine(math.radians(60), 0.2, 2)
    e0 = np.array([0.05, -0.03])
    q0, qd0 = reference(0.0)
    run = true_state_loop(plant, law_of({"type": "computed_torque", "bandwidth_hz": 2.0}), reference, PERIOD, 2.0,
                          q0 - e0, qd0)  # fmt: skip
    assert np.abs(run["tau"]).max() < 0.9 * LIMIT  # never saturated: the law acts as written
    omega, t = 2 * math.pi * 2.0, run["t"]
    e = reference(t)[0] - run["q"]
    closed = e0 * ((1 + omega * t) * np.exp(-omega * t))[:, None]
    bound = omega * PERIOD * np.abs(e0)
    assert np.all(np.abs(e - closed) <= bound), np.abs(e - closed).max(axis=0) / bound
    assert np.abs(e[-1]).max() < 0.02 * np.abs(e0).max()


def _settled_error(plant, entry, q_star, kp, kd, duration=4.0, **kw):
    run = true_state_loop(plant, law_of(entry, kp, kd), Held(q_star), PERIOD, duration, q_star, np.zeros(2), **kw)
    return q_star - run["q"][-1], run


def test_gravity_compensation_holds_the_pose_where_pd_settles_at_g_over_kp():
    """The perpendicular robot (the parallel one's joints carry no gravity) held at q* = (20°, 40°),
    frictionless: PD alone settles where Kp·e = g(q* − e), which a fixed point of the hand
    calculation e = g(q* − e)/Kp gives (g by mj_rne through a separate MjData); PD + g(q̂) has no
    steady error (its equilibrium is e = 0)."""
    plant, q_star, kp, kd = _plant("perpendicular"), np.radians([20.0, 40.0]), 400.0, 60.0
    data = mujoco.MjData(plant)

    def gravity(q):
        data.qpos[:], data.qvel[:] = q, 0.0
        mujoco.mj_forward(plant, data)
        return data.qfrc_bias.copy()

    expected = np.zeros(2)
    for _ in range(50):
        expected = gravity(q_star - expected) / kp
    assert np.abs(expected[1]) > np.radians(1.0)  # gravity loads joint 2 by over a degree of PD error
    pd, _ = _settled_error(plant, {"type": "pd"}, q_star, kp, kd)
    np.testing.assert_allclose(pd, expected, rtol=1e-4, atol=1e-7)
    compensated, _ = _settled_error(plant, {"type": "pd_gravity"}, q_star, kp, kd)
    assert np.abs(compensated).max() < 1e-6 * np.abs(expected).max() + 1e-9


def test_friction_feedforward_shrinks_the_steady_error_by_the_share_it_cancels():
    """The parallel robot with its friction (F_c = 32.65 N·m, b = 3.97 N·m·s/rad on joint 1), joint 1
    on a ramp at v = 0.5 rad/s, joint 2 held (so nothing couples into joint 1 at steady state): PD's
    steady error is e = (F_c + b·v)/Kp; a feedforward whose model holds a share s of the friction
    leaves e = (F_c(1 − s·tanh(v/v₀)) + b·v(1 − s))/Kp (hand calculation), s = 1 and s = 0.5."""
    plant, kp, kd, v = _plant("parallel", friction=True), 2000.0, 80.0, 0.5
    fc, b = plant.dof_frictionloss[0], plant.dof_damping[0]
    reference = Ramp([0.0, 0.0], [v, 0.0])
    v0 = math.radians(1.0)

    def steady(entry, share=None):
        model = None
        if share is not None:
            model = copy.copy(plant)
            model.dof_frictionloss[:], model.dof_damping[:] = plant.dof_frictionloss * share, plant.dof_damping * share
        run = true_state_loop(plant, law_of(entry, kp, kd), reference, PERIOD, 3.0, np.zeros(2), np.array([v, 0.0]),
                              control_model=model)  # fmt: skip
        return (reference(run["t"][-1])[0] - run["q"][-1])[0]

    pd = steady({"type": "pd"})
    assert pd == pytest.approx((fc + b * v) / kp, rel=0.01)
    for share in (1.0, 0.5):
        expected = (fc * (1 - share * math.tanh(v / v0)) + b * v * (1 - share)) / kp
        got = steady({"type": "pd_friction"}, share)
        assert got == pytest.approx(expected, rel=0.01, abs=0.01 * pd)


def test_pid_removes_the_steady_error_of_a_constant_disturbance():
    """The parallel robot frictionless, held at 0, a constant 20 N·m disturbance on joint 1 and
    −10 N·m on joint 2: PD settles at e = −d/Kp (hand calculation); the PID's integral brings the
    error to zero (below 1e-4 of PD's) within its bound (|Ki·∫e| ≤ 50 N·m)."""
    plant, kp, kd, d = _plant("parallel"), 800.0, 60.0, np.array([20.0, -10.0])
    pd, _ = _settled_error(plant, {"type": "pd"}, np.zeros(2), kp, kd, disturbance=d)
    np.testing.assert_allclose(pd, -d / kp, rtol=1e-4)
    entry = {"type": "pid", "ki": 4000.0, "integral_limit": 50.0}
    pid, run = _settled_error(plant, entry, np.zeros(2), kp, kd, duration=6.0, disturbance=d)
    assert np.abs(pid).max() < 1e-4 * np.abs(pd).max()
    np.testing.assert_allclose(run["parts"][-1]["u_i"], -d, rtol=1e-3)


def test_a_sliding_mode_through_the_model_reaches_its_boundary_layer_when_the_reaching_law_says():
    """Through the exact frictionless model, with Kp = Kd = 0 and the true state, ṡ = −K·sat(s/φ)
    per joint: from s₀ = λe₀ outside the layer s reaches φ at t = (|s₀| − φ)/K, and stays within it
    (within one control period of the reaching time, and |s| ≤ φ after), the torque never at its limit."""
    plant, reference = _plant("perpendicular"), sine(math.radians(45), 0.1, 2)
    slope, gain, layer = 10.0, 10.0, math.radians(5.0)
    e0 = np.array([0.05, -0.03])
    q0, qd0 = reference(0.0)
    entry = {"type": "sliding_mode", "slope": slope, "switching_gain": gain, "boundary_layer_deg_s": 5.0, "uses_model": True}
    run = true_state_loop(plant, law_of(entry), reference, PERIOD, 1.0, q0 - e0, qd0)
    assert np.abs(run["tau"]).max() < 0.9 * LIMIT  # never saturated: the law acts as written
    s = np.array([p["s"] for p in run["parts"]])
    reached = (np.abs(slope * e0) - layer) / gain
    for j in range(2):
        first = np.flatnonzero(np.abs(s[:, j]) <= layer)[0]
        assert abs(run["t"][first] - reached[j]) <= PERIOD + 1e-12, (j, run["t"][first], reached[j])
        assert np.all(np.abs(s[first:, j]) <= layer * (1 + 1e-6))
