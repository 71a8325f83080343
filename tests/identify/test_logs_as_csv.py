"""Logs as users have them: the CSV format of docs/guide/robots.md, read by identify and checked by
validate; mrrsim's own Parquet names a file robot's joints as a CSV must; the example CSV gives
back the plant it was logged on (shoulder friction 3.0 N·m, elbow damping 0.6 N·m·s/rad, payload
5.5 kg: the values its config's header states, set on the run that made it)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from mrrsim.cli import main
from mrrsim.config import load_experiment
from mrrsim.experiment import run
from mrrsim.identify.logs import read_log

EXAMPLES = Path(__file__).parents[2] / "examples" / "identify"


@pytest.fixture
def examples(tmp_path):
    """examples/identify/ copied, so that nothing is written into the checkout."""
    shutil.copytree(EXAMPLES, tmp_path / "identify", ignore=shutil.ignore_patterns("logs"))
    return tmp_path / "identify"


def test_validate_reads_each_recording_and_names_missing_columns(examples, capsys):
    (examples / "arm2_log.csv").write_text("t,q_a,tau_a\n0,0,0\n0.01,0,0\n0.02,0,0\n")
    assert main(["validate", str(examples / "arm2_csv.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing column(s) q_shoulder, q_elbow, tau_shoulder, tau_elbow" in err


def test_validate_reads_the_example_csv(examples, capsys):
    assert main(["validate", str(examples / "arm2_csv.yaml")]) == 0
    assert "200 samples of joints shoulder, elbow" in capsys.readouterr().out


@pytest.mark.slow
def test_the_example_csv_gives_back_the_plant_it_was_logged_on(examples, tmp_path, capsys):
    assert main(["identify", str(examples / "arm2_csv.yaml"), "--logs", str(tmp_path / "logs")]) == 0
    printed = capsys.readouterr().out
    assert "named arm2_identified so that it runs beside arm2" in printed
    (directory,) = (tmp_path / "logs").iterdir()
    identified = yaml.safe_load((directory / "identified.yaml").read_text())
    joints = {j["name"]: j for j in identified["joints"]}
    assert joints["shoulder"]["friction"] == pytest.approx(3.0, abs=0.01)
    assert joints["elbow"]["damping"] == pytest.approx(0.6, abs=0.01)
    assert identified["payload"]["mass"] == pytest.approx(5.5, abs=0.01)


def test_mrrsim_s_parquet_names_a_file_robot_s_joints_as_a_csv_does(examples, tmp_path):
    config = load_experiment(examples / "excite.yaml", ["sim.duration=0.3", "record.sinks=[parquet]"])
    directory = run(config, tmp_path / "logs", progress=False, figures=False).directory
    table = pq.read_table(directory / "arm2__pd.parquet")
    assert {"joint_state.q_meas.shoulder", "control.tau.elbow"} <= set(table.column_names)
    assert not any(".joint1" in n for n in table.column_names)
    # the same columns written as the documented CSV read back equal
    names = ["t", "q_shoulder", "q_elbow", "tau_shoulder", "tau_elbow"]
    columns = ["joint_state.t", "joint_state.q_meas.shoulder", "joint_state.q_meas.elbow", "control.tau.shoulder", "control.tau.elbow"]
    data = np.column_stack([table.column(c).to_numpy() for c in columns])
    (tmp_path / "log.csv").write_text(",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in data))
    from_parquet = read_log(directory / "arm2__pd.parquet", ["shoulder", "elbow"])
    from_csv = read_log(tmp_path / "log.csv", ["shoulder", "elbow"])
    for name in ("t", "q", "tau"):
        np.testing.assert_array_equal(getattr(from_parquet, name), getattr(from_csv, name))


def test_a_parquet_recording_made_before_the_joint_names_is_still_read(tmp_path):
    t = np.arange(5) * 0.01
    old = {"joint_state.t": t, "joint_state.q_meas.joint1": t * 2, "joint_state.q_meas.joint2": t * 3,
           "control.tau.joint1": t + 1, "control.tau.joint2": t + 2}  # fmt: skip
    pq.write_table(pa.table(old), tmp_path / "old.parquet")
    log = read_log(tmp_path / "old.parquet", ["shoulder", "elbow"])
    np.testing.assert_array_equal(log.q, np.column_stack([t * 2, t * 3]))
    np.testing.assert_array_equal(log.tau, np.column_stack([t + 1, t + 2]))
