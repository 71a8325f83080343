"""Sweeps: axes and keys, points and their hashes, lock-step batches against one suite per
point, resume, failing points, Dask (a real LocalCluster and a running cluster by address),
and the tables read back with pyarrow."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from mrrsim.config import ConfigError, ExperimentConfig
from mrrsim.config.overrides import set_key
from mrrsim.resources import configs_dir
from mrrsim.sweep import points, run_sweep
from mrrsim.sweep.run import load_sweep

PAPER = configs_dir() / "paper_handtuned.yaml"
SHORT = {
    "sim.duration": 0.6,
    "controllers": [
        {"name": "PD", "type": "pd"},
        {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"},
        {"name": "IT2 varying", "type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9]},
    ],
}


def write_sweep(tmp_path: Path, axes: list[dict], **extra) -> Path:
    document = {"name": "t", "base": str(PAPER), "set": {**SHORT, **extra.pop("set", {})}, "axes": axes, **extra}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_set_key_reaches_list_elements_by_index_star_and_name():
    data = {"robots": [{"name": "a", "p": {"m": 1}}, {"name": "b", "p": {"m": 2}}], "x": None}
    set_key(data, "robots.*.p.m", 5)
    assert [r["p"]["m"] for r in data["robots"]] == [5, 5]
    set_key(data, "robots.b.p.m", 7)
    set_key(data, "robots.0.q", [1])
    set_key(data, "x.y", 3)  # a null section becomes a mapping
    assert data["robots"][1]["p"]["m"] == 7 and data["robots"][0]["q"] == [1] and data["x"] == {"y": 3}
    data["robots"][0]["q"].append(2)
    with pytest.raises(ConfigError, match="no element of robots is named 'c'"):
        set_key(data, "robots.c.p", 1)
    with pytest.raises(ConfigError, match="robots.5 is not an index of a list of 2"):
        set_key(data, "robots.5.p", 1)
    with pytest.raises(ConfigError, match="expected a dotted key"):
        set_key(data, "robots..p", 1)


def test_points_are_the_product_of_the_axes_hashed_by_their_resolved_config(tmp_path):
    axes = [
        {"key": "tuning.m", "label": "m", "linspace": {"start": 0.2, "stop": 0.6, "num": 3}},
        {"key": "robots.*.modules.payload.params.mass", "label": "payload", "values": [0.0, 6.8]},
        {"key": "seed", "random": {"low": 0, "high": 100, "draws": 2, "integer": True}},
    ]
    sweep = load_sweep(write_sweep(tmp_path, axes, seed=4))
    found = points(sweep, tmp_path)
    assert len(found) == 3 * 2 * 2 and len({p.key for p in found}) == 12
    assert [p.values["m"] for p in found[::4]] == pytest.approx([0.2, 0.4, 0.6])
    rng = np.random.default_rng([4, 2])  # the third axis's draws, seeded by (seed, position)
    assert [p.values["seed"] for p in found[:2]] == list(rng.integers(0, 100, 2, endpoint=True))
    first = found[0].config
    assert isinstance(first, ExperimentConfig) and first.tuning.m == 0.2 and first.seed == found[0].values["seed"]
    assert all(r.modules[-1].params.mass == 0.0 for r in first.robots)  # every robot's payload
    assert [r.name for r in first.robots] == ["parallel", "perpendicular"]  # labels kept
    again = points(load_sweep(write_sweep(tmp_path, axes, seed=4)), tmp_path)
    assert [p.key for p in again] == [p.key for p in found]  # deterministic
    with pytest.raises(ConfigError, match="are the same experiment"):
        points(load_sweep(write_sweep(tmp_path, [{"key": "tuning.m", "values": [0.5, 0.5]}])), tmp_path)
    with pytest.raises(ConfigError, match=r"tuning.mm: unknown key \(did you mean 'm'\?\)"):
        points(load_sweep(write_sweep(tmp_path, [{"key": "tuning.mm", "values": [1]}])), tmp_path)
    with pytest.raises(ConfigError, match="exactly one of values, linspace, random"):
        load_sweep(write_sweep(tmp_path, [{"key": "tuning.m"}]))


def test_batched_sweep_equals_one_suite_per_point_and_resumes(tmp_path):
    """The lock-step batch (points of different m and payload in one Batch, their controllers in
    one vectorised group) gives each point what running its config alone as a suite gives."""
    from mrrsim.experiment import run_suite
    from mrrsim.experiment.report import run_entries

    axes = [
        {"key": "tuning.m", "label": "m", "values": [0.2, 0.6]},
        {"key": "robots.*.modules.payload.params.mass", "label": "payload", "values": [0.0, 6.8]},
    ]
    path = write_sweep(tmp_path, axes, batch_points=3)
    out = tmp_path / "out"
    outcome = run_sweep(path, out=out, progress=False)
    assert (outcome.points, outcome.ran, outcome.skipped, outcome.failed) == (4, 4, 0, 0)
    for point in points(load_sweep(path), tmp_path):
        record = json.loads((out / "points" / f"{point.key}.json").read_text())
        alone = run_entries(point.config, run_suite(point.config, progress=False))
        assert record["status"] == "done" and record["values"] == point.values
        for ours, theirs in zip(record["runs"], alone, strict=True):
            assert (ours["robot"], ours["controller"]) == (theirs["robot"], theirs["controller"])
            np.testing.assert_allclose(ours["mse_deg2"], theirs["mse_deg2"], rtol=1e-12)
            np.testing.assert_allclose(ours["rms_torque_nm"], theirs["rms_torque_nm"], rtol=1e-12)
    # Resume: nothing to do; then a lost point (and a torn temporary file) is run again, alone.
    assert run_sweep(path, out=out, progress=False).ran == 0
    lost = sorted((out / "points").glob("*.json"))[1]
    lost.unlink()
    (out / "points" / f".{lost.stem}.x.tmp").write_text("{")
    again = run_sweep(path, out=out, progress=False)
    assert (again.ran, again.skipped) == (1, 3) and lost.is_file()


def test_a_diverging_point_is_recorded_with_its_reason_and_the_sweep_goes_on(tmp_path):
    import pyarrow.parquet as pq

    axes = [{"key": "tuning.kp", "label": "kp", "values": [150.0, 1.0e7]}]
    path = write_sweep(tmp_path, axes, set={"robots": ["parallel"]})
    outcome = run_sweep(path, out=tmp_path / "out", progress=False)
    assert (outcome.points, outcome.failed) == (2, 1)
    records = {
        r["values"]["kp"]: r for r in map(json.loads, map(Path.read_text, (tmp_path / "out" / "points").glob("*.json")))
    }
    assert records[150.0]["status"] == "done" and records[150.0]["failure"] is None
    bad = records[1.0e7]
    assert bad["status"] == "failed" and "parallel / " in bad["failure"] and "t = " in bad["failure"]
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    assert len(table) == 2 * 3 and {r["kp"] for r in table} == {150.0, 1.0e7}
    failed = [r for r in table if r["status"] == "failed"]
    assert failed and all(r["kp"] == 1.0e7 and r["failure"] for r in failed)
    good = [r for r in table if r["kp"] == 150.0]
    for row in good:  # the table holds exactly what the point files hold
        run = next(x for x in records[150.0]["runs"] if x["controller"] == row["controller"])
        assert [row["mse_deg2_j1"], row["mse_deg2_j2"]] == run["mse_deg2"]
    pd_row = next(r for r in good if r["controller"] == "PD")
    it2 = next(r for r in good if r["controller"] == "IT2 fixed")
    assert it2["pim_percent_j1"] == pytest.approx(
        (pd_row["mse_deg2_j1"] - it2["mse_deg2_j1"]) / pd_row["mse_deg2_j1"] * 100
    )
    csv_lines = (tmp_path / "out" / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 1 + 6 and csv_lines[0].startswith("point,kp,robot,controller,status,failure")


@pytest.mark.slow
def test_dask_local_cluster_and_a_running_scheduler_give_the_in_process_results(tmp_path, monkeypatch):
    from distributed import LocalCluster

    axes = [{"key": "tuning.n", "label": "n", "values": [0.3, 0.55, 0.8]}]
    path = write_sweep(tmp_path, axes, set={"robots": ["parallel"]}, plots=[{"kind": "line", "x": "n"}])
    here = run_sweep(path, out=tmp_path / "here", progress=False)
    local = run_sweep(path, out=tmp_path / "local", workers=2, progress=False)
    assert (tmp_path / "local" / "dask-scratch").is_dir()
    with LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None, processes=True) as cluster:
        monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
        remote = run_sweep(path, out=tmp_path / "remote", progress=False)
    assert here.ran == local.ran == remote.ran == 3

    def runs_of(directory: Path) -> dict:
        return {p.name: json.loads(p.read_text())["runs"] for p in (directory / "points").glob("*.json")}

    assert runs_of(tmp_path / "here") == runs_of(tmp_path / "local") == runs_of(tmp_path / "remote")
    figure = tmp_path / "here" / "line_mse_deg2_n_parallel.png"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_summary_intervals_by_hand_and_the_sweep_command(tmp_path, mrrsim_cli):
    from scipy import stats

    from mrrsim.sweep.table import summary

    rows = [
        {"point": f"p{k}", "robot": "r", "controller": c, "status": "done", "mse_deg2_j1": v}
        for k, (a, b) in enumerate([(1.0, 2.0), (2.0, 2.5), (3.0, 2.8)])
        for c, v in (("A", a), ("B", b))
    ]
    text = summary(rows)
    half = stats.t.ppf(0.975, 2) * np.std([1.0, 2.0, 3.0], ddof=1) / math.sqrt(3)
    assert f"| r | A | 3 | 2 ± {half:.2g} |" in text
    assert "- r, joint 1: A <(67%) B" in text  # A's mean is lower; A beats B at 2 of 3 points

    path = write_sweep(tmp_path, [{"key": "tuning.m", "values": [0.4]}], set={"robots": ["parallel"]})
    out = mrrsim_cli("sweep", str(path), "--out", str(tmp_path / "o"), "--quiet")
    assert out.returncode == 0, out.stderr
    assert "1 points: 1 run, 0 already stored, 0 failed" in out.stdout
    assert (tmp_path / "o" / "summary.md").is_file() and (tmp_path / "o" / "sweep.yaml").is_file()
    bad = mrrsim_cli("sweep", str(path), "--set", "axes.0.key=tuning.mm", "--out", str(tmp_path / "o2"))
    assert bad.returncode == 2 and "tuning.mm" in bad.stderr and "Traceback" not in bad.stderr
    both = mrrsim_cli("sweep", str(path), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert both.returncode == 2 and "not both" in both.stderr


def test_the_shipped_sweeps_validate():
    for name, count in (("mn_grid", 400), ("payload", 11), ("noise_seeds", 20)):
        path = configs_dir() / "sweeps" / f"{name}.yaml"
        assert len(points(load_sweep(path), path.parent)) == count


def test_plant_parameter_axes_reach_the_compiled_models(tmp_path):
    """Friction and gear ratio of a joint module, swept by name, arrive in the model each run
    simulates: the joint's frictionloss, the motor's gear and its command range (limit / gear)."""
    import mujoco

    from mrrsim.experiment.build import robot_model

    axes = [
        {"key": "robots.parallel.modules.joint2.params.friction", "label": "friction", "values": [0.5, 3.0]},
        {"key": "robots.parallel.modules.joint2.params.gear_ratio", "label": "gear", "values": [80.0, 160.0]},
    ]
    found = points(load_sweep(write_sweep(tmp_path, axes, set={"robots": ["parallel"]})), tmp_path)
    for point in found:
        model = robot_model(point.config.robots[0])
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "joint2/hinge")
        motor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "joint2/motor")
        assert model.dof_frictionloss[model.jnt_dofadr[joint]] == point.values["friction"]
        assert model.actuator_gear[motor, 0] == point.values["gear"]
        assert model.actuator_ctrlrange[motor, 1] == pytest.approx(80.0 / point.values["gear"])


@pytest.mark.parametrize("kill", ["SIGINT", "SIGKILL"])
def test_a_sweep_stopped_mid_way_keeps_the_finished_points_and_a_rerun_resumes(tmp_path, kill):
    """Ctrl-C, or a real SIGKILL (an OOM kill, a killed cluster job), once two points are stored:
    only whole point files are left, and a re-run runs exactly the others."""
    import signal
    import subprocess
    import sys
    import time

    axes = [{"key": "tuning.m", "linspace": {"start": 0.1, "stop": 1.0, "num": 16}}]
    path = write_sweep(tmp_path, axes, set={"robots": ["parallel"], "sim.duration": 2.0}, batch_points=1)
    out = tmp_path / "out"
    script = Path(sys.executable).with_name("mrrsim")
    process = subprocess.Popen(  # SIGINT as a terminal gives it, even where this runs as a background job
        [str(script), "sweep", str(path), "--out", str(out), "--quiet"],
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((out / "points").glob("*.json"))) < 2:
        time.sleep(0.05)
    process.send_signal(getattr(signal, kill))
    _, err = process.communicate(timeout=120)
    if kill == "SIGINT":
        assert process.returncode == 130 and "run it again to resume" in err, err
    else:
        assert process.returncode == -signal.SIGKILL
    stored = list((out / "points").glob("*.json"))
    assert 2 <= len(stored) < 16
    assert all(json.loads(p.read_text())["status"] == "done" for p in stored)  # whole files only
    again = run_sweep(path, out=out, progress=False)
    assert (again.ran, again.skipped, again.failed) == (16 - len(stored), len(stored), 0)


def test_a_full_disk_mid_sweep_is_one_clear_error_and_a_rerun_resumes(tmp_path, tmpfs, mrrsim_cli):
    import subprocess

    """A sweep whose output is a 24 KiB tmpfs: the point that does not fit stops it with one
    line naming the file and the kernel's error, exit 3; given room, a re-run resumes."""
    axes = [{"key": "tuning.m", "linspace": {"start": 0.1, "stop": 1.0, "num": 12}}]
    path = write_sweep(tmp_path, axes, set={"robots": ["parallel"], "sim.duration": 0.3}, batch_points=1)
    disk = tmpfs("24k")
    done = mrrsim_cli("sweep", str(path), "--out", str(disk / "out"), "--quiet")
    assert done.returncode == 3 and "Traceback" not in done.stderr, done.stderr
    assert done.stderr.count("\n") == 1 and "No space left on device" in done.stderr and "make room" in done.stderr
    stored = len(list((disk / "out" / "points").glob("*.json")))
    assert 0 < stored < 12
    subprocess.run(["mount", "-o", "remount,size=1m", str(disk)], check=True)  # room made
    again = run_sweep(path, out=disk / "out", progress=False)
    assert (again.ran, again.skipped, again.failed) == (12 - stored, stored, 0)


def test_a_batch_that_raises_fails_its_points_only(tmp_path):
    """A controller that raises mid-run takes its batch down; with one point per batch, only
    that point is failed, with the error, and the other point's results stand."""
    failing = {"name": "X", "type": "custom", "path": "custom_laws:FailsAfter", "params": {"calls": 5}}
    axes = [{"key": "controllers.1", "label": "x", "values": [failing, {"name": "X", "type": "pd"}]}]
    path = write_sweep(tmp_path, axes, set={"robots": ["parallel"]}, batch_points=1)
    outcome = run_sweep(path, out=tmp_path / "out", progress=False)
    assert (outcome.points, outcome.failed) == (2, 1)
    records = [json.loads(p.read_text()) for p in (tmp_path / "out" / "points").glob("*.json")]
    bad = next(r for r in records if r["status"] == "failed")
    good = next(r for r in records if r["status"] == "done")
    assert bad["values"]["x"]["type"] == "custom" and bad["runs"] == [] and "RuntimeError" in bad["failure"]
    assert [r["controller"] for r in good["runs"]] == ["PD", "X", "IT2 varying"]
