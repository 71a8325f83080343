"""The fixed-rate loop on real MuJoCo physics: timing, hold, delay, saturation, sensors, failures."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from mrrsim.config import standard_robot
from mrrsim.control import PD, ControlLaw, TrackingController, sine
from mrrsim.robot import build
from mrrsim.config.experiment import DisturbanceConfig, PayloadChangeConfig, SimConfig
from mrrsim.sim import Encoder, Run, simulate


@pytest.fixture(scope="module")
def perpendicular():
    return build(standard_robot("perpendicular"))[0]


class Constant(ControlLaw):
    """τ = a fixed torque per joint, whatever the error."""

    def __init__(self, tau):
        self.tau = np.asarray(tau, dtype=float)

    def __call__(self, e, e_dot, dt):
        return np.broadcast_to(self.tau, e.shape).copy(), {}


def _run(law, ref=None, seed=0, **kw):
    ref = ref or sine(np.pi / 2, 0.05, 2)
    return Run(
        TrackingController(law, ref, 0.01),
        Encoder(kw.pop("counts", None), kw.pop("noise", 0.0), np.random.default_rng(seed)),
        np.random.default_rng(seed + 1),
        **kw,
    )


def _settings(**kw):
    """Loop settings without the configs' default safety limits, unless given."""
    return SimConfig(**{"q_limit_deg": None, "qd_limit_deg_s": None, **kw})


def test_period_must_be_a_multiple_of_the_timestep():
    with pytest.raises(ValueError, match="not a whole multiple"):
        _settings(duration=1.0, physics_dt=0.001, control_period=0.0125 + 1e-4)
    assert _settings(duration=1.0, physics_dt=0.001, control_period=0.01).substeps == 10


def test_starts_on_the_reference_and_pd_tracks(perpendicular):
    """The robot starts at q_d(0), q̇_d(0); PD keeps it near the (4.51) reference."""
    (trace,) = simulate(perpendicular, [_run(PD([300, 300], [30, 30]))], _settings(duration=2.0))
    assert len(trace) == 200 and trace.failure is None
    np.testing.assert_allclose(trace.q[0], trace.q_d[0], atol=1e-12)
    np.testing.assert_allclose(trace.qd[0], trace.qd_d[0], atol=1e-12)
    assert np.abs(trace.e).max() < np.radians(10)


def test_saturation_at_the_model_torque_limit_and_commanded_kept(perpendicular):
    """A 500 N·m command is applied as the joint's 80 N·m limit; the Trace keeps both."""
    (trace,) = simulate(perpendicular, [_run(Constant([500.0, -500.0]))], _settings(duration=0.05))
    np.testing.assert_allclose(trace.tau_cmd, np.tile([500.0, -500.0], (5, 1)))
    np.testing.assert_allclose(trace.tau, np.tile([80.0, -80.0], (5, 1)))


def test_actuation_delay_shifts_the_command_by_whole_ticks(perpendicular):
    """With delay d the torque applied at tick k is the command of tick k − d (zero before)."""
    (trace,) = simulate(perpendicular, [_run(PD([300, 300], [30, 30]))], _settings(duration=0.3, delay_ticks=3))
    np.testing.assert_allclose(trace.tau[:3], 0.0)
    np.testing.assert_allclose(trace.tau[3:], np.clip(trace.tau_cmd[:-3], -80, 80))


def test_zero_order_hold_matches_stepping_mujoco_by_hand(perpendicular):
    """One control period with the command held equals 10 mj_steps with ctrl = τ/gear, by hand."""
    (trace,) = simulate(perpendicular, [_run(Constant([5.0, 20.0]))], _settings(duration=0.02), threads=1)
    model = perpendicular
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = sine(np.pi / 2, 0.05, 2)(0.0)
    data.ctrl[:] = np.array([5.0, 20.0]) / 100.0
    for _ in range(10):
        mujoco.mj_step(model, data)
    np.testing.assert_allclose(trace.q[1], data.qpos, rtol=1e-9, atol=1e-12)


def test_encoder_quantizes_and_noise_is_seeded(perpendicular):
    """q_meas is a multiple of 2π/counts; the same seed gives a bit-identical trace, another seed does not."""
    settings = _settings(duration=0.5)
    runs = [
        _run(PD([300, 300], [30, 30]), counts=4096, noise=0.0),
        _run(PD([300, 300], [30, 30]), noise=1e-3, seed=7),
        _run(PD([300, 300], [30, 30]), noise=1e-3, seed=7),
        _run(PD([300, 300], [30, 30]), noise=1e-3, seed=8),
    ]
    quantized, a, b, c = simulate(perpendicular, runs, settings)
    res = 2 * np.pi / 4096
    np.testing.assert_allclose(quantized.q_meas / res, np.round(quantized.q_meas / res), atol=1e-9)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.q_meas, b.q_meas)
    assert not np.array_equal(a.q_meas, c.q_meas)
    assert np.std(a.q_meas - a.q) == pytest.approx(1e-3, rel=0.2)


def test_disturbance_and_payload_change_move_the_plant(perpendicular):
    """A step τ_d on joint 2 appears in the Trace and PD's steady torque answers it; dropping the
    payload to 0 kg at 0.5 s removes its gravity load, so the steady torque on joint 2 changes by
    m·g·L = 6.8·9.81·0.35 = 23.3 N·m (hand calculation, as in the plant tests)."""
    settings = _settings(duration=2.5)
    pd = lambda: PD([400, 400], [20, 20])  # noqa: E731  (stable at 100 Hz even without the payload)
    ref = sine(0.0, 0.05, 2)  # hold q = 0: joint 2's link horizontal, gravity torque maximal
    base, disturbed, lighter = simulate(
        perpendicular,
        [
            _run(pd(), ref),
            _run(pd(), ref, disturbances=(DisturbanceConfig(kind="step", joint=2, magnitude=10.0, start=0.5),)),
            _run(pd(), ref, payload_changes=(PayloadChangeConfig(time=0.5, mass=0.0),)),
        ],
        settings,
    )
    assert disturbed.tau_d[60, 1] == 10.0 and disturbed.tau_d[40, 1] == 0.0
    # Within the joint's 2 N·m Coulomb friction band, which lets PD settle anywhere inside it.
    assert abs(disturbed.tau[-1, 1] - base.tau[-1, 1]) == pytest.approx(10.0, abs=2.5)
    drop = base.tau[-1, 1] - lighter.tau[-1, 1]
    assert drop == pytest.approx(-6.8 * 9.81 * 0.35, abs=2.5)


def test_divergence_stops_only_that_run_and_names_time_and_joint(perpendicular):
    """A destabilising controller and a tight angle limit: each run stops with when and which
    joint; a good run beside them goes on to the end."""

    class Unstable(ControlLaw):
        def __call__(self, e, e_dot, dt):
            return -500.0 * e - 50 * e_dot, {}

    settings = _settings(duration=2.0, q_limit_deg=60)
    good, bad = simulate(
        perpendicular,
        [_run(PD([300, 300], [30, 30]), sine(0.2, 0.05, 2)), _run(Unstable(), sine(0.2, 0.05, 2))],
        settings,
    )
    assert good.failure is None and len(good) == 200
    assert (
        bad.failure is not None and "t = " in bad.failure and "joint" in bad.failure and "exceeds ±60.0°" in bad.failure
    )
    assert len(bad) < 200


def test_nan_torque_is_caught_not_silently_reset(perpendicular):
    """MuJoCo would zero a NaN control silently (and reset a diverged simulation, which the loop
    disables); the loop stops such a run and says why."""
    (trace,) = simulate(perpendicular, [_run(Constant([np.nan, 0.0]))], _settings(duration=0.5))
    assert trace.failure == "t = 0.000 s: the controller's torque for joint 1 (joint1) is not finite"


def _joined(blocks: list[list], run: int, field: str) -> np.ndarray:
    return np.concatenate([getattr(block[run], field) for block in blocks])


def test_on_block_streams_every_tick_once_and_stops_with_a_failing_run(perpendicular):
    """Blocks of 7 ticks, joined, are the returned traces; a run that diverges gets empty blocks
    after its last tick and its failure from the block it stopped in."""

    class Unstable(ControlLaw):
        def __call__(self, e, e_dot, dt):
            return -500.0 * e - 50 * e_dot, {}

    blocks: list[list] = []
    settings = _settings(duration=1.0, q_limit_deg=60)
    runs = [_run(PD([300, 300], [30, 30]), sine(0.2, 0.05, 2)), _run(Unstable(), sine(0.2, 0.05, 2))]
    good, bad = simulate(perpendicular, runs, settings, on_block=blocks.append, block_ticks=7)
    assert [len(b[0]) for b in blocks] == [7] * 14 + [2]
    for i, trace in enumerate((good, bad)):
        for field in ("t", "q", "qd", "q_meas", "q_d", "tau_cmd", "tau"):
            np.testing.assert_array_equal(_joined(blocks, i, field), getattr(trace, field), err_msg=field)
    stopped_in = len(bad) // 7
    assert all(b[1].failure is None for b in blocks[:stopped_in])
    assert all(b[1].failure == bad.failure and len(b[1]) == 0 for b in blocks[stopped_in + 1 :])
    with pytest.raises(ValueError, match="block_ticks"):
        simulate(perpendicular, runs, settings, on_block=blocks.append, block_ticks=0)


def test_an_exception_mid_run_first_hands_on_every_completed_tick(perpendicular):
    """A law that raises on its 24th call: on_block has received exactly ticks 0-22, then the
    exception propagates."""

    class Breaks(ControlLaw):
        calls = 0

        def __call__(self, e, e_dot, dt):
            Breaks.calls += 1
            if Breaks.calls == 24:
                raise RuntimeError("broken")
            return 300 * e + 30 * e_dot, {}

    blocks: list[list] = []
    with pytest.raises(RuntimeError, match="broken"):
        simulate(perpendicular, [_run(Breaks())], _settings(duration=1.0), on_block=blocks.append, block_ticks=10)
    np.testing.assert_allclose(_joined(blocks, 0, "t"), np.arange(23) * 0.01)
    assert [len(b[0]) for b in blocks] == [10, 10, 3]


def test_a_noisy_encoder_sharing_its_generator_is_refused(perpendicular):
    """The loop draws an encoder's noise ahead of its readings, so its generator must be its own."""
    shared = np.random.default_rng(0)
    law = PD([300, 300], [30, 30])
    run = Run(TrackingController(law, sine(np.pi / 2, 0.05, 2), 0.01), Encoder(None, 1e-3, shared), shared)
    with pytest.raises(ValueError, match="run 0: its noisy encoder shares its random generator"):
        simulate(perpendicular, [run], _settings(duration=0.1))
