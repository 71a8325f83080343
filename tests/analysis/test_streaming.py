"""Streaming metrics against the full trace's, decimated traces against the full one, and a
record whose memory does not grow with the run's length (tracemalloc, the real loop)."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from mrrsim.analysis import Window, metrics
from mrrsim.analysis.streaming import StreamingMetrics
from mrrsim.config import standard_robot
from mrrsim.config.experiment import SimConfig
from mrrsim.control import PD, PointToPoint, TrackingController, sine
from mrrsim.control.fuzzy_pd import FuzzyPD
from mrrsim.fuzzy import macvicar_whelan_rule_base
from mrrsim.robot import build
from mrrsim.sim import Encoder, Run, simulate


@pytest.fixture(scope="module")
def perpendicular():
    return build(standard_robot("perpendicular"))[0]


def _varying() -> FuzzyPD:
    return FuzzyPD(
        [macvicar_whelan_rule_base("it2")],
        "tsk5",
        [150.0, 150.0],
        [15.0, 15.0],
        10.0,
        np.radians(2.0),
        np.radians(10.0),
        {"m": 0.45, "n": 0.55},
        lam=[1.0, 1.9],
        adaptation="gradient",
    )


def _runs(n: int = 2, noise: float = 0.0) -> list[Run]:
    laws = [PD([150.0, 150.0], [15.0, 15.0]), _varying()]
    return [
        Run(
            TrackingController(laws[i % 2], sine(np.pi / 2, 0.05, 2), 0.01),
            Encoder(409600, noise, np.random.default_rng(i)),
            np.random.default_rng(i + 10),
        )
        for i in range(n)
    ]


SETTINGS = SimConfig(duration=3.0)


def test_streaming_metrics_equal_the_full_traces(perpendicular):
    """Blocks of 7 ticks, intervals of 0.55 s (bins straddle blocks): the window's metrics equal
    metrics() of the full trace, and each interval's equal the brute-force ones, to 1e-12."""
    window = Window(0.3, 2.5)
    theta0 = _varying().theta0[0]
    streamed = [StreamingMetrics(2, window, 0.55, None), StreamingMetrics(2, window, 0.55, theta0)]

    def feed(block):
        for m, trace in zip(streamed, block):
            m.add(trace)

    traces = simulate(perpendicular, _runs(noise=np.radians(0.05)), SETTINGS, on_block=feed, block_ticks=7)
    for m, trace in zip(streamed, traces):
        full, online = metrics(trace, window), m.metrics()
        for field in ("mse_deg2", "max_abs_error_deg", "rms_torque", "peak_torque"):
            np.testing.assert_allclose(getattr(online, field), getattr(full, field), rtol=1e-12, atol=0, err_msg=field)
        assert online.samples == full.samples
        intervals = m.intervals()
        assert len(intervals.start) == 6  # [0, 0.55), …, [2.75, 3.3)
        e = np.degrees(trace.e)
        for i, start in enumerate(intervals.start):
            inside = (trace.t >= start - 1e-12) & (trace.t < start + 0.55 - 1e-12)
            np.testing.assert_allclose(intervals.mse_deg2[i], np.mean(e[inside] ** 2, axis=0), rtol=1e-12)
            np.testing.assert_allclose(
                intervals.rms_torque[i], np.sqrt(np.mean(trace.tau[inside] ** 2, axis=0)), rtol=1e-12
            )
            np.testing.assert_allclose(intervals.peak_torque[i], np.abs(trace.tau[inside]).max(axis=0), rtol=1e-12)
            assert intervals.samples[i] == inside.sum()
            if m.theta0 is not None:
                drift = np.abs(trace.controller["theta"][inside] - theta0).max(axis=(0, 2))
                np.testing.assert_allclose(intervals.theta_drift[i], drift, rtol=1e-12)
    assert streamed[0].intervals().theta_drift is None and streamed[1].intervals().theta_drift.max() > 0


def test_an_empty_window_is_an_error():
    m = StreamingMetrics(2, Window(10.0, 11.0), 1.0)
    with pytest.raises(ValueError, match="no samples in the evaluation window"):
        m.metrics()


@pytest.mark.parametrize("every", [1, 3, 8])
def test_kept_traces_are_every_kth_tick_of_the_full_trace(perpendicular, every):
    full = simulate(perpendicular, _runs(), SETTINGS)
    kept = simulate(perpendicular, _runs(), SETTINGS, block_ticks=7, keep_every=every)
    for a, b in zip(full, kept):
        for field in ("t", "q", "qd", "q_meas", "q_d", "qd_d", "tau_cmd", "tau", "tau_d"):
            np.testing.assert_array_equal(getattr(b, field), getattr(a, field)[::every], err_msg=field)
        assert sorted(b.controller) == sorted(a.controller)
        for key in a.controller:
            np.testing.assert_array_equal(b.controller[key], a.controller[key][::every], err_msg=key)


@pytest.mark.parametrize("every", [None, 4])
@pytest.mark.parametrize("start_deg", [0.0, 10.0])
def test_a_run_that_stops_early_still_gets_its_trace_and_failure(perpendicular, every, start_deg):
    """±1° limits: the 90° sine leaves them at tick 4, a reference starting at 10° at tick 0."""
    settings = SimConfig(duration=1.0, q_limit_deg=1.0)
    (run,) = _runs(1)
    if start_deg:
        start = np.radians([start_deg, start_deg])
        run.controller = TrackingController(PD(150.0, 15.0), PointToPoint(start, start, 1.0), 0.01)
    (trace,) = simulate(perpendicular, [run], settings, keep_every=every)
    assert len(trace) <= 1 and "exceeds" in trace.failure


def test_blocks_handed_on_from_a_reused_record_are_copies(perpendicular):
    """With the record reused block after block, the blocks kept by on_block are still each
    block's own ticks: joined, they are the full trace."""
    blocks = []
    simulate(perpendicular, _runs(), SETTINGS, on_block=blocks.append, block_ticks=7, keep_every=None)
    full = simulate(perpendicular, _runs(), SETTINGS)
    for i, trace in enumerate(full):
        for field in ("q", "tau"):
            joined = np.concatenate([getattr(b[i], field) for b in blocks])
            np.testing.assert_array_equal(joined, getattr(trace, field), err_msg=field)
        np.testing.assert_array_equal(
            np.concatenate([b[i].controller["u_pd"] for b in blocks]), trace.controller["u_pd"]
        )


def _peak(perpendicular, duration: float, keep_every) -> int:
    settings = SimConfig(duration=duration)
    runs = _runs(4)
    tracemalloc.start()
    try:
        simulate(perpendicular, runs, settings, block_ticks=500, keep_every=keep_every)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.slow
def test_a_decimated_or_unkept_run_takes_memory_that_does_not_grow_with_its_length(perpendicular):
    """Peak traced memory of the same runs over 5 s and 30 s: flat when nothing is kept, and
    when the kept trace is decimated to the same length (60 s every 12th tick, 10 s every 2nd);
    six times larger for full traces."""
    assert _peak(perpendicular, 30.0, None) < 1.1 * _peak(perpendicular, 5.0, None)
    assert _peak(perpendicular, 60.0, 12) < 1.1 * _peak(perpendicular, 10.0, 2)
    assert _peak(perpendicular, 30.0, 1) > 4 * _peak(perpendicular, 5.0, 1)
