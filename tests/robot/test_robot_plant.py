"""The assembled MRR as a plant: the robot-manipulator properties of Sec. 4.3, in real MuJoCo."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from mrrsim.config import standard_robot
from mrrsim.robot import RobotDescription, RobotReadout, build

G = 9.81
# Default module values (models/modules/*.xml), for the hand calculations below.
LINK_LENGTH, LINK_MASS, PAYLOAD_MASS = 0.35, 1.0, 6.8
BASE_MASS, HOUSING_MASS, FLANGE_MASS = 10.0, 1.6, 0.3
GEAR, ROTOR_INERTIA = 100.0, 3.7e-5


def _plant(name: str, **overrides):
    description = standard_robot(name)
    if overrides:
        data = description.model_dump()
        for module in data["modules"]:
            if module["module"] == "joint":
                module["params"].update(overrides)
        description = RobotDescription.model_validate(data)
    model, _ = build(description)
    return model, mujoco.MjData(model), RobotReadout.from_model(model)


def _mass_matrix(model, data, q):
    data.qpos[:] = q
    data.qvel[:] = 0
    mujoco.mj_forward(model, data)
    m = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, m)
    return m


def _bias(model, data, q, qd):
    data.qpos[:] = q
    data.qvel[:] = qd
    mujoco.mj_forward(model, data)
    return data.qfrc_bias.copy()


GRID = [np.array(q) for q in itertools.product(np.linspace(-2.9, 2.9, 7), repeat=2)]


@pytest.mark.parametrize("name", ["parallel", "perpendicular"])
def test_joint_axes_are_as_named(name):
    """Parallel: both axes vertical (Fig. 4.4). Perpendicular: joint 1 vertical, joint 2 horizontal (Fig. 4.9)."""
    model, data, robot = _plant(name)
    assert robot.n_joints == 2 and model.nu == 2
    for q in GRID[::5]:
        data.qpos[:] = q
        mujoco.mj_forward(model, data)
        a1, a2 = (data.xaxis[j.joint_id] for j in robot.joints)
        np.testing.assert_allclose(a1, [0, 0, 1], atol=1e-12)
        if name == "parallel":
            np.testing.assert_allclose(a2, [0, 0, 1], atol=1e-12)
        else:
            assert abs(a1 @ a2) < 1e-12 and abs(a2[2]) < 1e-12


@pytest.mark.parametrize("name", ["parallel", "perpendicular"])
def test_mass_matrix_symmetric_positive_definite_bounded(name):
    """Property 1 of Sec. 4.3: M(q) = Mᵀ ≻ 0 and ‖M(q)‖ ≤ M_B over a grid of q."""
    model, data, _ = _plant(name)
    eig = []
    for q in GRID:
        m = _mass_matrix(model, data, q)
        np.testing.assert_allclose(m, m.T, atol=1e-14)
        eig.append(np.linalg.eigvalsh(m))
    eig = np.array(eig)
    assert eig.min() > 0.1  # at least the reflected rotor inertia gear²·J_m = 0.37 kg·m² helps
    # Bounded: the payload 0.7 m out with both joints' reflected inertia stays under 10 kg·m².
    assert eig.max() < 10.0


def test_reflected_rotor_inertia_is_gear_squared_times_armature():
    """MuJoCo 4 puts gear²·J_m on the joint: raising J_m by ΔJ raises M_ii by N²·ΔJ."""
    q = np.array([0.3, -0.7])
    m0 = _mass_matrix(*_plant("parallel")[:2], q)
    m1 = _mass_matrix(*_plant("parallel", rotor_inertia=ROTOR_INERTIA + 1e-5)[:2], q)
    np.testing.assert_allclose(np.diag(m1 - m0), [GEAR**2 * 1e-5] * 2, rtol=1e-9)
    m2 = _mass_matrix(*_plant("parallel", gear_ratio=160.0)[:2], q)
    np.testing.assert_allclose(np.diag(m2 - m0), [(160.0**2 - GEAR**2) * ROTOR_INERTIA] * 2, rtol=1e-9)


@pytest.mark.parametrize("name", ["parallel", "perpendicular"])
def test_skew_symmetry(name):
    """Property 3 of Sec. 4.3: q̇ᵀ(Ṁ − 2V_m)q̇ = 0, with Ṁ by central differences along q̇ and
    V_m q̇ = bias(q, q̇) − bias(q, 0) from MuJoCo's bias forces."""
    model, data, _ = _plant(name)
    rng = np.random.default_rng(0)
    h = 1e-6
    for _ in range(20):
        q, qd = rng.uniform(-2.5, 2.5, 2), rng.uniform(-3, 3, 2)
        m_dot = (_mass_matrix(model, data, q + h * qd) - _mass_matrix(model, data, q - h * qd)) / (2 * h)
        vm_qd = _bias(model, data, q, qd) - _bias(model, data, q, np.zeros(2))
        value = qd @ m_dot @ qd - 2 * qd @ vm_qd
        assert abs(value) < 1e-6 * max(1.0, abs(qd @ m_dot @ qd))


def test_gravity_torque_of_the_perpendicular_configuration_by_hand():
    """G(q) of (4.11) for configuration 2, by hand.

    Joint 1's axis is vertical, so gravity exerts no torque about it. Joint 2's frame is link
    1's end frame turned -90° about x, in which gravity is (0, +g, 0) whatever q1. A mass m at
    (pₓ, 0) in joint 2's output frame then gives the generalized gravity force m·g·pₓ·cos q2:
    link 2 (COM at L/2) and the payload (COM over the link's end, at L). MuJoCo's bias is
    minus that: G₂(q) = −g·cos q2·(m_link·L/2 + m_payload·L).
    """
    model, data, _ = _plant("perpendicular")
    for q1, q2 in [(0.0, 0.0), (1.1, 0.4), (-2.0, 1.2), (0.7, -2.5), (2.5, 2.9)]:
        g = _bias(model, data, np.array([q1, q2]), np.zeros(2))
        expected = -G * np.cos(q2) * (LINK_MASS * LINK_LENGTH / 2 + PAYLOAD_MASS * LINK_LENGTH)
        assert g[0] == pytest.approx(0.0, abs=1e-10)
        assert g[1] == pytest.approx(expected, rel=1e-9)


def test_parallel_configuration_feels_no_gravity():
    """Both axes vertical: G(q) = 0 at every pose."""
    model, data, _ = _plant("parallel")
    for q in GRID[::3]:
        np.testing.assert_allclose(_bias(model, data, q, np.zeros(2)), 0.0, atol=1e-10)


@pytest.mark.parametrize("name", ["parallel", "perpendicular"])
def test_free_swing_conserves_energy(name):
    """With damping and friction off, RK4 at 0.1 ms: kinetic + potential energy stays constant
    over 2 s of free motion (drift < 1e-6 of the energy that changes form). The perpendicular
    robot swings under gravity; the parallel one, in a horizontal plane, trades kinetic energy
    between its coupled joints."""
    model, data, _ = _plant(name, damping=0.0, friction=0.0)
    model.opt.timestep = 1e-4
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data.qpos[:] = [0.0, 0.5]
    data.qvel[:] = [0.3, 0.0] if name == "perpendicular" else [0.4, -0.6]  # joint 1 stays clear of ±170°
    mujoco.mj_forward(model, data)
    energies, exchanged, reach = [], [], 0.0
    for _ in range(20000):
        mujoco.mj_step(model, data)
        energies.append(data.energy.sum())
        reach = max(reach, float(np.abs(data.qpos).max()))
        # the form energy changes into: potential when swinging, else joint 2's share of kinetic
        exchanged.append(data.energy[0] if name == "perpendicular" else 0.5 * data.qvel[1] ** 2)
    assert reach < np.radians(170)  # no joint-limit impact, which would dissipate energy
    swing = np.ptp(exchanged)
    assert swing > (10.0 if name == "perpendicular" else 0.01)  # the robot really moves
    assert np.ptp(energies) < 1e-6 * max(swing, np.mean(energies))


@pytest.mark.parametrize("name", ["parallel", "perpendicular"])
def test_total_mass_and_payload(name):
    """Total mass: base + 2 joint modules + 2 links + the 6.8 kg payload of Sec. 4.4.1."""
    model, _, robot = _plant(name)
    expected = BASE_MASS + 2 * (HOUSING_MASS + FLANGE_MASS) + 2 * LINK_MASS + PAYLOAD_MASS
    assert mujoco.mj_getTotalmass(model) == pytest.approx(expected)
    assert model.body(robot.payload_body).name.endswith("payload/payload")
    assert model.body_mass[robot.payload_body] == pytest.approx(PAYLOAD_MASS)
