"""mrrsim identify: known parameters recovered from noisy logs, what the data cannot separate is
reported, every log format gives the same fit, and nothing reads the simulator's true state."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml

from mrrsim.config import ExperimentConfig, load_experiment, validate
from mrrsim.config.robot import inline_standard_robots
from mrrsim.experiment import run, run_suite
from mrrsim.identify.fit import fit
from mrrsim.identify.logs import JointLog, read_log
from mrrsim.identify.plant import plant_model
from mrrsim.resources import configs_dir
from mrrsim.robot import robot_spec
from mrrsim.config import standard_robot

#: The true robot: every fitted value moved from the parallel robot's defaults (friction 2, damping 1,
#: rotor inertia 3.7e-5, payload 6.8).
TRUE = {
    "joints.joint1.friction": 3.0, "joints.joint2.friction": 1.4,
    "joints.joint1.damping": 1.6, "joints.joint2.damping": 0.6,
    "joints.joint1.rotor_inertia": 5e-5, "joints.joint2.rotor_inertia": 3e-5,
    "payload.mass": 5.5,
}
BOUNDS = {
    "joints.joint1.friction": (0, 10), "joints.joint2.friction": (0, 10),
    "joints.joint1.damping": (0, 10), "joints.joint2.damping": (0, 10),
    "joints.joint1.rotor_inertia": (1e-6, 2e-4), "joints.joint2.rotor_inertia": (1e-6, 2e-4),
    "payload.mass": (0.1, 20),
}
EXCITE = {"kind": "multisine", "components": [
    {"amplitude_deg": [40, 30], "frequency_hz": [0.7, 1.1]},
    {"amplitude_deg": [20, 25], "frequency_hz": [1.9, 0.4], "phase_deg": 30}]}


def _config(plant: dict, seed: int, reference=EXCITE, duration=2.0, noise=0.01) -> ExperimentConfig:
    data = yaml.safe_load((configs_dir() / "paper_handtuned.yaml").read_text())
    data.update(robots=["parallel"], seed=seed, reference=reference, controllers=[{"name": "PD", "type": "pd"}])
    data["sim"]["duration"] = duration
    data["sensor"].update(noise_std_deg=noise, rate={"kind": "difference"})  # 409600 counts/rev: quantised too
    inline_standard_robots(data)
    robot = data["robots"][0]
    for key, value in plant.items():
        if key == "payload.mass":
            robot["payload"] = {"mass": value}
        else:
            _, joint, name = key.split(".")
            robot.setdefault("joints", {}).setdefault(joint, {})[name] = value
    return validate(data, ExperimentConfig, "test")


def _log(config: ExperimentConfig) -> JointLog:
    trace = run_suite(config, progress=False)[0].trace
    return JointLog("sim", trace.t, trace.q_meas, trace.tau)  # what a real robot logs: no q, no qd


def _plant():
    return plant_model(robot_spec(standard_robot("parallel")), 0.001)


@pytest.mark.slow
def test_known_parameters_are_recovered_within_their_intervals_and_predict_a_held_out_reference():
    """10 noise seeds from the defaults: each true value inside its 95 % interval in >= 8; on a
    held-out reference the identified robot's RMS q error against the true one is <= 25 % of the
    default robot's."""
    inside = np.zeros(len(TRUE), dtype=int)
    first = None
    for seed in range(10):
        result = fit(_plant(), [_log(_config(TRUE, seed))], BOUNDS)
        assert all(e.identified for e in result.estimates), [e.status for e in result.estimates]
        inside += [abs(e.value - TRUE[e.key]) <= e.interval for e in result.estimates]
        first = first or result
    assert np.all(inside >= 8), dict(zip(TRUE, inside))
    held_out = {"kind": "sine", "amplitude_deg": 90.0, "frequency_hz": 0.05}
    identified = {e.key: e.kept for e in first.estimates}
    q = {name: run_suite(_config(p, 0, held_out, 20.0, 0.0), progress=False)[0].trace.q
         for name, p in (("true", TRUE), ("identified", identified), ("default", {}))}
    rms = {name: float(np.sqrt(np.mean((q[name] - q["true"]) ** 2))) for name in ("identified", "default")}
    assert rms["default"] > 1e-3 and rms["identified"] <= 0.25 * rms["default"], rms


def test_what_the_data_cannot_separate_is_reported_not_fitted():
    """Armature and rotor inertia enter only as armature + gear²·rotor_inertia; under a reference
    that never reverses (a 0.02 Hz sine over 2 s: the rate stays near 0.2 rad/s) Coulomb friction and
    damping act alike. Both pairs are reported not separable and keep the robot's values (under the
    reversing multisine the recovery test identifies both)."""
    log = _log(_config(TRUE, 0))
    result = fit(_plant(), [log], {"joints.joint1.armature": (0, 1), "joints.joint1.rotor_inertia": (1e-6, 2e-4)})
    assert [e.status for e in result.estimates] == [
        "not separable from joints.joint1.rotor_inertia", "not separable from joints.joint1.armature"]
    assert all(e.kept == e.nominal for e in result.estimates)
    keys = ["joints.joint1.friction", "joints.joint1.damping"]
    plant = {k: TRUE[k] for k in keys}
    ramp = {"kind": "sine", "amplitude_deg": 90.0, "frequency_hz": 0.02}
    never_reverses = fit(_plant(), [_log(_config(plant, 0, ramp))], {k: BOUNDS[k] for k in keys})
    assert [e.status for e in never_reverses.estimates] == [
        "not separable from joints.joint1.damping", "not separable from joints.joint1.friction"]


def _ros2_bag(path, log: JointLog, names: list[str]) -> None:
    from mcap_ros2.writer import Writer

    schema_text = "\n".join([
        "std_msgs/Header header", "string[] name", "float64[] position", "float64[] velocity", "float64[] effort",
        "=" * 80, "MSG: std_msgs/Header", "builtin_interfaces/Time stamp", "string frame_id",
        "=" * 80, "MSG: builtin_interfaces/Time", "int32 sec", "uint32 nanosec"])
    with path.open("wb") as handle:
        writer = Writer(handle)
        schema = writer.register_msgdef("sensor_msgs/msg/JointState", schema_text)
        for t, q, tau in zip(log.t, log.q, log.tau):
            ns = int(round(t * 1e9))
            message = {"header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": ""},
                       "name": names[::-1], "position": list(q[::-1]), "velocity": [], "effort": list(tau[::-1])}
            writer.write_message("/joint_states", schema, message, log_time=ns, publish_time=ns)
        writer.finish()


def test_every_log_format_gives_the_same_fit_and_the_true_state_is_never_read(tmp_path):
    """One run recorded as MCAP and Parquet, written out as CSV and as a ROS 2 bag (joints listed in
    another order): the same fit from each; and a Parquet file whose true q and qd are NaN fits the same."""
    plant = {"joints.joint1.friction": 3.0, "payload.mass": 5.5}  # what is fitted, the rest as the robot's
    config = _config(plant, 3, duration=1.0).model_copy(
        update={"record": _config(plant, 3).record.model_copy(update={"sinks": ["mcap", "parquet"]})})
    outcome = run(config, tmp_path / "logs", True, False, False)
    mcap_file, parquet_file = sorted(outcome.directory.glob("*.mcap"))[0], sorted(outcome.directory.glob("*.parquet"))[0]
    labels = _plant().labels
    base = read_log(parquet_file, labels)
    with (tmp_path / "log.csv").open("w", newline="") as handle:
        out = csv.writer(handle)
        out.writerow(["t", "q_joint1", "q_joint2", "tau_joint1", "tau_joint2"])
        out.writerows(np.column_stack([base.t, base.q, base.tau]).tolist())
    _ros2_bag(tmp_path / "bag.mcap", base, labels)
    table = pq.read_table(parquet_file)
    for name in table.column_names:
        if name.startswith(("joint_state.q.", "joint_state.qd.")):
            table = table.set_column(table.column_names.index(name), name, pa.array(np.full(len(table), np.nan)))
    pq.write_table(table, tmp_path / "blinded.parquet")
    bounds = {"joints.joint1.friction": (0, 10), "payload.mass": (0.1, 20)}
    fits = {}
    for path in (mcap_file, parquet_file, tmp_path / "log.csv", tmp_path / "bag.mcap", tmp_path / "blinded.parquet"):
        log = read_log(path, labels)
        assert np.array_equal(log.q, base.q) and np.array_equal(log.tau, base.tau)
        assert np.abs(log.t - base.t).max() <= 1e-9  # a ROS 2 stamp holds whole nanoseconds
        fits[path.name] = np.array([e.value for e in fit(_plant(), [log], bounds).estimates])
    for name, values in fits.items():
        assert np.allclose(values, fits[parquet_file.name], rtol=1e-6, atol=0), (name, values)
    assert abs(fits[parquet_file.name][0] - 3.0) < 0.1 and abs(fits[parquet_file.name][1] - 5.5) < 0.05


def test_identify_command_writes_the_identified_robot_that_run_takes_by_path(tmp_path, mrrsim_cli, capsys):
    plant = {"joints.joint1.friction": 3.0, "payload.mass": 5.5}
    config = _config(plant, 1, duration=1.0).model_copy(
        update={"record": _config(plant, 1).record.model_copy(update={"sinks": ["parquet"]})})
    outcome = run(config, tmp_path / "logs", True, False, False)
    (tmp_path / "id.yaml").write_text(yaml.safe_dump({
        "name": "arm", "robot": "parallel",
        "parameters": [{"key": "joints.*.friction", "low": 0, "high": 10}, {"key": "payload.mass", "low": 0.1, "high": 20}],
        "recordings": [{"path": str(next(outcome.directory.glob("*.parquet")))}]}))
    done = mrrsim_cli("identify", str(tmp_path / "id.yaml"), "--logs", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    (out,) = (tmp_path / "out").iterdir()
    for name in ("parameters.md", "results.json", "identified.yaml", "fit.png", "report.html", "config.yaml"):
        assert (out / name).is_file(), name
    assert "| joints.joint1.friction | N·m | 2 |" in (out / "parameters.md").read_text()
    data = yaml.safe_load((configs_dir() / "paper_handtuned.yaml").read_text())
    data["robots"] = [str(out / "identified.yaml")]
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump(data))
    robot = load_experiment(tmp_path / "exp.yaml").robots[0]
    assert robot.name == "mrr_parallel_identified"
    assert abs(robot.modules[-1].params.mass - 5.5) < 0.05 and abs(robot.modules[1].params.friction - 3.0) < 0.1
    from mrrsim.cli import main  # the same entry point in-process, for the refusal

    assert main(["identify", str(tmp_path / "exp.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mrrsim identify: ") and "Traceback" not in err


def test_without_the_sysid_extra_identify_names_it():
    code = ("import mujoco.sysid as s; del s.optimize; from mrrsim.cli import main; "
            "raise SystemExit(main(['identify', 'any.yaml']))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 2 and "pip install 'mujoco[sysid]'" in done.stderr
