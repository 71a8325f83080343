"""The soak criteria on hand-made interval metrics."""

from __future__ import annotations

import math

import pytest

from mrrsim.analysis.soak import checks_table, soak_checks
from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.experiment.report import run_entries
from mrrsim.resources import configs_dir


def _run(controller, mse, rms, drift=None):
    intervals = {"length_s": 300.0, "start_s": [0.0, 300.0, 600.0], "mse_deg2": mse, "rms_torque_nm": rms}
    if drift is not None:
        intervals["max_theta_drift"] = drift
    return {"robot": "parallel", "controller": controller, "failed": False, "intervals": intervals}


def test_soak_checks_by_hand():
    record = {
        "values": {"noise_deg": 0.1},
        "runs": [
            _run("PD", [[1.0], [1.0], [1.0]], [[2.0], [2.0], [2.0]]),
            # RMS 2.9/2 = 1.45 passes; MSE 0.6/0.5 = 1.2 passes (at the limit); drift 2.1/2.0 = 1.05 passes
            _run("good", [[0.9], [0.5], [0.6]], [[3.0], [2.9], [2.9]], [[1.0], [2.0], [2.1]]),
            # RMS 3.2/2 = 1.6 fails; MSE 0.7/0.5 = 1.4 fails; drift 2.2/2.0 = 1.1 fails
            _run("bad", [[0.9], [0.5], [0.7]], [[3.0], [3.0], [3.2]], [[1.0], [2.0], [2.2]]),
            # everything else passes, but its last MSE is 1.1 against PD's 1.0
            _run("worse", [[1.1], [1.1], [1.1]], [[2.0], [2.0], [2.0]]),
            # Θ never moved: 0 after 0 is settled
            _run("still", [[1.0], [1.0], [1.0]], [[2.0], [2.0], [2.0]], [[0.0], [0.0], [0.0]]),
            {"robot": "parallel", "controller": "broken", "failed": True, "failure": "diverged"},
        ],
    }
    checks = {c.controller: c for c in soak_checks([record], "PD")}
    good, bad = checks["good"], checks["bad"]
    assert (good.rms_ratio, good.mse_ratio, good.drift_ratio) == pytest.approx((1.45, 1.2, 1.05))
    assert (good.baseline_mse_ratio, bad.baseline_mse_ratio, checks["PD"].baseline_mse_ratio) == pytest.approx(
        (0.6, 0.7, 1)
    )
    assert checks["worse"].baseline_mse_ratio == pytest.approx(1.1) and not checks["worse"].passed
    assert good.passed and checks["PD"].passed and checks["still"].passed and checks["still"].drift_ratio == 1.0
    assert (bad.rms_ratio, bad.mse_ratio, bad.drift_ratio) == pytest.approx((1.6, 1.4, 1.1))
    assert not bad.passed and not checks["broken"].passed and math.isinf(checks["broken"].rms_ratio)
    twice = soak_checks([record, {**record, "values": {"noise_deg": 0.2}}], "PD")  # each record judged alike
    assert [c.passed for c in twice] == 2 * [c.passed for c in soak_checks([record], "PD")]
    table = checks_table(list(checks.values()))
    assert table.count("**no**") == 3 and "noise_deg = 0.1" in table


def _soak(*overrides: str) -> dict:
    """Four minutes of the paper suite's PD and varying controllers (0: PD, 1: T1 varying, 2: IT2
    varying) on the perpendicular robot under 0.1° encoder noise, with the paper's tuning and
    robust law unless ``overrides`` say otherwise, and the former 10 Hz low-pass rate estimate,
    whose noise (about 5°/s at 0.1°, against the observer's 0.5) shows the drift within minutes."""
    paper = load_experiment(configs_dir() / "paper_handtuned.yaml")
    kept = [
        c.model_dump(mode="json", by_alias=True, exclude_none=True)
        for c in paper.controllers
        if c.adapts or c.name == "PD"
    ]
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        [
            "sim.duration=240",
            "window.interval=60",
            "sensor.noise_std_deg=0.1",
            "robots=[perpendicular]",
            "sensor.rate={kind: lowpass, cutoff_hz: 10.0}",
            f"controllers={kept}",
            *overrides,
        ],
    )
    checks = soak_checks([{"values": {}, "runs": run_entries(config, run_suite(config, progress=False))}], "PD")
    return {(c.controller, c.joint): c for c in checks}


@pytest.mark.slow
def test_a_noisy_run_drifts_with_the_plain_law_and_holds_with_the_paper_default():
    """Four minutes at 0.1° with the 10 Hz low-pass, joint 2 (the payload's): with the plain
    gradient law both varying controllers' Θ keep growing (≥ 25 % per minute) and their RMS
    torque is twice PD's; with the paper's σ-modification and dead zone T1 varying (the issue's
    worst case) passes all four checks, and IT2 varying the torque and MSE checks, its Θ still settling (it does over
    the hour). Joint 1's RMS torque is 2-3× PD's there for every fuzzy controller, fixed or
    varying: the fuzzy term's gain on ė, K_u/ė_range, is four times Kd (docs/guide/sensing.md,
    "Long noisy runs"), which is why the paper config now takes the observer's rate."""
    plain = _soak("controllers.1.robust={kind: none}", "controllers.2.robust={kind: none}")
    default = _soak()
    for name in ("T1 varying", "IT2 varying"):
        assert plain[name, 2].drift_ratio > 1.25 and plain[name, 2].rms_ratio > 1.9
        assert default[name, 2].rms_ratio <= 1.5 and default[name, 2].mse_ratio <= 1.2
        assert default[name, 2].drift_ratio < plain[name, 2].drift_ratio
    assert default["T1 varying", 2].passed
