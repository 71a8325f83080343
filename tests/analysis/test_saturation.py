"""Saturation is reported: a run driven into its torque limit has each joint's share of the
window's ticks at the limit in results.json, a † in the table with the shares below it, and a
warning line on the console; a run that never reaches its limit shows none of them. The oracle is
the share counted by hand from the recorded τ against the limit the test set."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from mrrsim.analysis.metrics import Window, metrics
from mrrsim.analysis.streaming import StreamingMetrics
from mrrsim.cli import main
from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir

LIMIT = 2.0  # N·m on joint 1: the paper's PD needs about 3.7 N·m on the 90° sine


def _config(tmp_path, limit: float | None):
    robot = yaml.safe_load((configs_dir() / "robots" / "parallel.yaml").read_text())
    robot["name"] = "weak"
    if limit is not None:
        robot["joints"] = {"joint1": {"torque_limit": limit}}
    document = yaml.safe_load((configs_dir() / "paper_handtuned.yaml").read_text())
    document.update(robots=[robot], controllers=document["controllers"][:2])  # PD and T1 fixed
    document["sim"]["duration"] = 3.0
    path = tmp_path / "weak.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_a_run_at_its_torque_limit_is_counted_marked_and_warned(tmp_path, capsys):
    path = _config(tmp_path, LIMIT)
    assert main(["run", str(path), "--logs", str(tmp_path / "logs"), "--quiet", "--no-figures", "--no-record"]) == 0
    printed = capsys.readouterr()
    (directory,) = (tmp_path / "logs").iterdir()
    runs = json.loads((directory / "results.json").read_text())["runs"]
    config = load_experiment(path)
    for result, entry in zip(run_suite(config, progress=False), runs):
        by_hand = float(np.mean(np.abs(result.trace.tau[:, 0]) >= LIMIT - 1e-9))  # the recorded τ against the limit set
        assert by_hand > 0.3  # joint 1 really saturates
        assert entry["saturation_share"][0] == pytest.approx(by_hand, abs=1e-12)
        assert f"| {entry['controller']} † |" in (directory / "table.md").read_text()
        share = max(entry["saturation_share"])
        assert f"warning: weak / {entry['controller']} sat at its torque limit on up to {100 * share:.1f} %" in printed.err
    assert "† at the torque limit on more than 1 % of the window's ticks: PD (joint 1 " in printed.out


def test_a_run_below_its_limit_has_no_mark(tmp_path, capsys):
    path = _config(tmp_path, None)
    assert main(["run", str(path), "--logs", str(tmp_path / "logs"), "--quiet", "--no-figures", "--no-record"]) == 0
    printed = capsys.readouterr()
    (directory,) = (tmp_path / "logs").iterdir()
    runs = json.loads((directory / "results.json").read_text())["runs"]
    assert all(r["saturation_share"] == [0.0, 0.0] for r in runs)
    assert "†" not in (directory / "table.md").read_text() and "†" not in printed.out and "warning" not in printed.err


def test_the_streamed_share_is_the_whole_trace_s():
    """results.json's share comes from the streamed metrics; the whole trace's metrics agree."""
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=1", "robots=[parallel]", "controllers=[{name: PD, type: pd}]", "baseline=PD"])
    (result,) = run_suite(config, progress=False)
    peak = float(np.abs(result.trace.tau[:, 0]).max())
    limit = np.array([peak, 1e3])  # joint 1's limit at its own peak: the peak ticks count
    whole = metrics(result.trace, Window(0.0, None), limit)
    streamed = StreamingMetrics(2, Window(0.0, None), 0.25, None, limit)
    streamed.add(result.trace)
    assert streamed.metrics().saturation == pytest.approx(whole.saturation, abs=0)
    assert whole.saturation[0] == np.mean(np.abs(result.trace.tau[:, 0]) >= peak * (1 - 1e-9)) > 0
    assert whole.saturation[1] == 0
