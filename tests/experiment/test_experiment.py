"""Experiment configs, suites, reports and the run/validate commands."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from mrrsim.analysis import TABLES_4_3_4_4, Window, metrics, pim
from mrrsim.config import ConfigError, load_experiment
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir
from mrrsim.sim import Trace

PAPER = configs_dir() / "paper_handtuned.yaml"


def _config(tmp_path, **changes):
    data = yaml.safe_load(PAPER.read_text())
    data.update(changes)
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_pim_reproduces_the_thesis_tables():
    """PIm = (MSE_PD − MSE_c)/MSE_PD × 100 gives Tables 4.3-4.4's printed PIm from their MSEs.

    One printed entry disagrees with its own MSEs: Table 4.4, T1 varying, joint 2 prints 8.34 %
    where (0.5709 − 0.5129)/0.5709 = 10.16 %.
    """
    for robot, rows in TABLES_4_3_4_4.items():
        base = rows["PD"][0]
        for name, (mse, printed) in rows.items():
            if name == "PD":
                continue
            for j in range(2):
                value = float(pim(base, mse)[j])
                if (robot, name, j) == ("perpendicular", "T1 varying", 1):
                    assert value == pytest.approx(10.16, abs=0.01) and printed[j] == 8.34
                else:
                    assert value == pytest.approx(printed[j], abs=0.02)


def test_metrics_by_hand_and_window():
    """(4.52) MSE in deg², RMS and peak τ, max |e|, only over the window."""
    t = np.arange(4) * 0.5
    q_d = np.zeros((4, 1))
    q = np.radians([[1.0], [2.0], [-3.0], [10.0]])
    tau = np.array([[1.0], [-2.0], [2.0], [50.0]])
    z = np.zeros((4, 1))
    trace = Trace(t, q, z, q, q_d, z, tau, tau, z, {})
    m = metrics(trace, Window(0.0, 1.5))
    assert m.samples == 3 and m.mse_deg2[0] == pytest.approx((1 + 4 + 9) / 3)
    assert m.max_abs_error_deg[0] == pytest.approx(3.0)
    assert m.rms_torque[0] == pytest.approx(np.sqrt(9 / 3)) and m.peak_torque[0] == 2.0
    with pytest.raises(ValueError, match="no samples"):
        metrics(trace, Window(5.0, 6.0))


@pytest.mark.parametrize(
    "changes, message",
    [
        (
            {"sim": {"physics_dt": 0.001, "control_period": 0.0105}},
            "sim: control_period 0.0105 s is not a whole multiple",
        ),
        ({"sim": {"duratoin": 5}}, "sim.duratoin: unknown key (did you mean 'duration'?)"),
        ({"sim": {"duration": -1}}, "sim.duration: Input should be greater than 0"),
        ({"baseline": "LQR"}, "baseline 'LQR' is not one of the controllers"),
        ({"controllers": [{"name": "x", "type": "fuzzy_fixed", "sets": "t3"}]}, "controllers.0.sets"),
        ({"reference": {"kind": "square"}}, "reference: Input tag 'square' found using 'kind' does not match any of the expected tags"),
        ({"robots": [{"name": "r", "modules": [{"name": "g", "module": "gripper"}]}]}, "robots.0"),
        ({"robots": ["parallel", "parallel"]}, "robot names must be unique"),
        ({"record": {"pose_decimation": 0}}, "record.pose_decimation: Input should be greater than or equal to 1"),
    ],
)
def test_bad_configs_are_rejected_before_running(tmp_path, changes, message):
    """Unknown keys, wrong types and out-of-range values: the file, the key and what was expected."""
    path = _config(tmp_path, **changes)
    with pytest.raises(ConfigError) as err:
        load_experiment(path)
    assert str(path) in str(err.value) and message in str(err.value)


def test_set_overrides_go_through_validation(tmp_path):
    config = load_experiment(PAPER, ["sim.duration=2.5", "controllers.3.engine=km", "tuning.kp=[100, 120]"])
    assert config.sim.duration == 2.5 and config.controllers[3].engine == "km" and config.tuning.kp == [100, 120]
    with pytest.raises(ConfigError, match=r"with --set sim.duration=-2.*sim.duration: Input should be greater than 0"):
        load_experiment(PAPER, ["sim.duration=-2"])
    with pytest.raises(ConfigError, match="is not an index"):
        load_experiment(PAPER, ["controllers.9.engine=km"])


def test_suite_runs_every_robot_and_controller_and_a_failure_does_not_stop_it():
    """A diverging user controller is reported failed with its reason; the others complete."""
    config = load_experiment(
        PAPER,
        [
            "sim.duration=3",
            "robots=[perpendicular]",
            "controllers=[{name: PD, type: pd}, {name: mine, type: custom, path: 'custom_laws:Scaled', params: {gain: 300}},"
            " {name: bad, type: custom, path: 'custom_laws:Unstable'}]",
            "sim.q_limit_deg=120",
        ],
    )
    results = run_suite(config, progress=False)
    by_name = {r.controller: r for r in results}
    assert by_name["PD"].failure is None and by_name["mine"].failure is None
    assert "u_user" in by_name["mine"].trace.controller
    assert by_name["bad"].failure is not None and "joint" in by_name["bad"].failure and by_name["bad"].metrics is None
    from mrrsim.analysis.tables import all_tables
    from mrrsim.experiment.report import results_document

    table = all_tables(results, "PD", "the run")
    assert f"| bad | failed: {by_name['bad'].failure} |" in table
    doc = results_document(config, results)
    bad = next(r for r in doc["runs"] if r["controller"] == "bad")
    assert bad["failed"] and bad["failure"] == by_name["bad"].failure and "mse_deg2" not in bad


def test_same_seed_gives_identical_results():
    """Determinism: the same config and seed give bit-identical traces, with sensor noise on."""
    overrides = ["sim.duration=1", "robots=[parallel]", "sensor.noise_std_deg=0.01"]
    a = run_suite(load_experiment(PAPER, overrides), progress=False)
    b = run_suite(load_experiment(PAPER, overrides), progress=False)
    c = run_suite(load_experiment(PAPER, overrides + ["seed=1"]), progress=False)
    assert all(np.array_equal(x.trace.q, y.trace.q) for x, y in zip(a, b))
    assert not np.array_equal(a[0].trace.q_meas, c[0].trace.q_meas)


@pytest.mark.slow
def test_run_command_writes_a_new_directory_each_time(tmp_path, mrrsim_cli):
    """`mrrsim run` prints the tables and writes config.yaml, results.json and table.md; a second
    run (the same entry point, in-process) never reuses the first one's directory."""
    from mrrsim.cli import main

    args = ("run", str(PAPER), "--set", "sim.duration=1", "--quiet", "--no-record", "--logs", str(tmp_path))
    first = mrrsim_cli(*args)
    assert first.returncode == 0, first.stderr
    assert main([*args, "--no-figures"]) == 0
    assert "| IT2 varying |" in first.stdout and "joint 2 PIm (%)" in first.stdout
    dirs = sorted(tmp_path.iterdir())
    assert len(dirs) == 2
    results = json.loads((dirs[0] / "results.json").read_text())
    assert results["complete"] and len(results["runs"]) == 10 and results["provenance"]["seed"] == 0
    assert results["runs"][1]["pim_percent"] and (dirs[0] / "table.md").read_text().startswith("**parallel**")
    assert yaml.safe_load((dirs[0] / "config.yaml").read_text())["sim"]["duration"] == 1.0
    # Figs. 4.5-4.8/4.10-4.13 (2 robots × 2 joints × T1/IT2), Appendix B (2 × 2), Θ(t) (2 × 2).
    pngs = sorted(p.name for p in dirs[0].glob("*.png"))
    assert (
        len(pngs) == 16 and "effort_perpendicular_joint2_it2.png" in pngs and "theta_parallel_it2_varying.png" in pngs
    )
    assert all((dirs[0] / p).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    assert not list(dirs[1].glob("*.png"))


def test_validate_command(mrrsim_cli, tmp_path):
    ok = mrrsim_cli("validate", str(PAPER))
    assert ok.returncode == 0 and "valid experiment config: 2 robot(s) × 5 controller(s)" in ok.stdout
    bad = mrrsim_cli("validate", str(PAPER), "--set", "sim.delay_ticks=-1")
    assert bad.returncode == 2 and "sim.delay_ticks: Input should be greater than or equal to 0" in bad.stderr


@pytest.mark.slow
def test_compare_command_shows_both_runs_and_the_change(tmp_path, mrrsim_cli, capsys):
    """`mrrsim compare A B`: MSE of both runs per joint, B − A, and PIm (the runs made in-process
    by the same entry point, the comparison by the console script)."""
    from mrrsim.cli import main

    for kp in ("150", "300"):
        args = ["run", str(PAPER), "--set", "sim.duration=1", "--set", "robots=[parallel]", "--set", f"tuning.kp={kp}"]
        assert main([*args, "--quiet", "--no-figures", "--no-record", "--logs", str(tmp_path / kp)]) == 0
    capsys.readouterr()
    a, b = (next((tmp_path / kp).iterdir()) for kp in ("150", "300"))
    out = mrrsim_cli("compare", str(a), str(b))
    assert out.returncode == 0, out.stderr
    row = next(line for line in out.stdout.splitlines() if line.startswith("| parallel | PD |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    mse_a, mse_b, delta = float(cells[2]), float(cells[3]), float(cells[4])
    assert delta == pytest.approx(mse_b - mse_a, abs=1e-4) and mse_b < mse_a  # a stiffer PD tracks better
    assert main(["compare", str(a), str(tmp_path)]) == 2
    assert "no results.json" in capsys.readouterr().err


@pytest.mark.parametrize(
    "reference",
    [
        "{kind: multisine, components: [{amplitude_deg: 30, frequency_hz: 0.1}, {amplitude_deg: [5, 10], frequency_hz: 0.5, phase_deg: 90}]}",
        "{kind: point_to_point, start_deg: 0, goal_deg: [45, -30], move_duration: 1.5, start_time: 0.2}",
    ],
)
def test_references_disturbances_payload_changes_and_window_from_config(reference):
    """Every config-only feature reaches the loop: the reference kinds, τ_d per joint, a payload
    change, and the metrics window (stated in the table header)."""
    config = load_experiment(
        PAPER,
        [
            "sim.duration=2",
            "robots=[perpendicular]",
            f"reference={reference}",
            "disturbances=[{kind: step, joint: 2, magnitude: 5.0, start: 0.5}, {kind: noise, joint: 1, magnitude: 0.5}]",
            "payload_changes=[{time: 1.0, mass: 2.0}]",
            "window={start: 0.5, end: 1.5}",
        ],
    )
    results = run_suite(config, progress=False)
    pd = results[0]
    assert pd.failure is None and pd.metrics.samples == 100
    assert np.all(pd.trace.tau_d[60:, 1] == 5.0) and np.std(pd.trace.tau_d[:, 0]) > 0.1
    from mrrsim.experiment.build import reference as build_reference

    q_d, _ = build_reference(config.reference, 2)(pd.trace.t)
    np.testing.assert_allclose(pd.trace.q_d, q_d)
    from mrrsim.analysis.tables import all_tables

    assert "MSE over t ∈ [0.5, 1.5) s" in all_tables(results, "PD", Window(0.5, 1.5).describe())


def test_validate_builds_controllers_so_late_errors_show_before_running(mrrsim_cli, capsys):
    """An unknown engine is a schema error; a per-joint list of the wrong length or a user
    controller that does not import is found by building, which validate does too (the console
    script for the first, the same entry point in-process for the others)."""
    from mrrsim.cli import main

    out = mrrsim_cli("validate", str(PAPER), "--set", "controllers.1.engine=bmm")
    assert out.returncode == 2 and "controllers.1.engine" in out.stderr
    assert main(["validate", str(PAPER), "--set", "tuning.kp=[1, 2, 3]"]) == 2
    assert "tuning.kp has 3 values for a robot with 2 joints" in capsys.readouterr().err
    assert main(["validate", str(PAPER), "--set", "controllers.0={name: PD, type: custom, path: 'nowhere:Law'}"]) == 2
    assert "cannot load 'nowhere:Law'" in capsys.readouterr().err


def test_experiment_run_is_the_entry_point_the_cli_uses(tmp_path):
    """experiment.run writes a new run directory and returns what it did; a config that cannot
    be built raises ConfigError before anything is written."""
    from mrrsim.experiment import run

    config = load_experiment(PAPER, ["sim.duration=0.5", "robots=[parallel]"])
    outcome = run(config, tmp_path / "logs", record=False, figures=False, progress=False)
    assert outcome.stopped is None and not outcome.failed and not outcome.figures and not outcome.recordings
    assert [r.controller for r in outcome.results] == [c.name for c in config.controllers]
    document = json.loads((outcome.directory / "results.json").read_text())
    assert document["complete"] and len(document["runs"]) == 5
    assert (outcome.directory / "table.md").read_text() == outcome.table + "\n"
    bad = load_experiment(PAPER, ["tuning.kp=[1, 2, 3]"])
    with pytest.raises(ConfigError, match="tuning.kp has 3 values for a robot with 2 joints"):
        run(bad, tmp_path / "bad", progress=False)
    assert not (tmp_path / "bad").exists()
