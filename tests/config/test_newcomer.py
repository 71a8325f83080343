"""What a newcomer meets at the command line: error messages with the key path they wrote and a
"did you mean", --set on a standard robot's plant keys, validate on every config kind, subsets by
label, and the thesis columns only where the run is the thesis's. Through the CLI's entry point,
the expected messages written out."""

from __future__ import annotations

import pytest
import yaml

from mrrsim.cli import main
from mrrsim.config import load_experiment
from mrrsim.experiment.build import robot_model
from mrrsim.experiment.thesis_world import thesis_robots
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout

PAPER = configs_dir() / "paper_handtuned.yaml"
MAIN = configs_dir() / "paper.yaml"  # the main job, on the thesis's plant


def _write(tmp_path, document: dict, name: str = "exp.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(document, sort_keys=False))
    return path


def _paper(**changes) -> dict:
    return {**yaml.safe_load(PAPER.read_text()), **changes}


def _errors(capsys, argv) -> list[str]:
    assert main(argv) == 2
    return capsys.readouterr().err.splitlines()


def test_errors_give_the_users_key_path_and_a_did_you_mean(tmp_path, capsys):
    document = _paper(
        reference={"kind": "sine", "frequncy_hz": 0.2},
        sim={"duraton": 20},
        controllers=[
            {"name": "PD", "type": "pd"},
            {"name": "IT2", "type": "fuzzy_fixed", "sets": "it3", "engin": "km"},
            {"name": "X", "type": "pdd"},
        ],
    )
    path = _write(tmp_path, document)
    lines = _errors(capsys, ["validate", str(path)])
    assert lines[0] == f"mrrsim validate: {path}: sim.duraton: unknown key (did you mean 'duration'?) (got 20)"
    assert f"{path}: reference.frequncy_hz: unknown key (did you mean 'frequency_hz'?) (got 0.2)" in lines
    assert f"{path}: controllers.1.sets: Input should be 'it2' or 't1' (did you mean 'it2'?) (got 'it3')" in lines
    assert f"{path}: controllers.1.engin: unknown key (did you mean 'engine'?) (got 'km')" in lines
    wrong_type = f"{path}: controllers.2: unknown controller type 'pdd' (did you mean 'pd'?)"
    assert any(line.startswith(wrong_type) for line in lines)
    assert not any("sine." in line or "Value error" in line for line in lines)  # no union tag, no pydantic prefix


def test_run_names_the_file_and_key_of_an_unknown_robot(tmp_path, capsys):
    path = _write(tmp_path, _paper(robots=["parallel", "paralel"]))
    assert _errors(capsys, ["run", str(path)]) == [
        f"mrrsim run: {path}: robots.1: unknown standard robot 'paralel' (did you mean 'parallel'?); expected one of "
        "['arm2', 'parallel', 'perpendicular', 'thesis_plant_parallel', 'thesis_plant_perpendicular', 'three_joint'], "
        "or a path (with a / or a .yaml, .xml, .urdf or .xacro "
        "suffix) (got 'paralel')"
    ]


def test_a_robot_entrys_errors_are_its_own_not_the_unions(tmp_path, capsys):
    robot = {"name": "r", "modules": [{"name": "base", "module": "base"}, {"name": "j", "module": "jiont"}]}
    path = _write(tmp_path, _paper(robots=[robot]))
    (line,) = _errors(capsys, ["validate", str(path)])
    assert line.startswith(
        f"mrrsim validate: {path}: robots.0.modules.1: unknown robot module 'jiont' (did you mean 'joint'?); "
        "registered: "
    )
    assert "base, joint, link, payload; plugins loaded:" in line  # mrrsim's own (and any plugin's, before them)
    key = ["validate", str(PAPER), "--set", "robots.0.joints.joint9.friction=0.1"]
    (line,) = _errors(capsys, key)
    assert line.endswith(
        "robots.0.joints.joint9: the robot has no joint module named 'joint9' (its joint modules: ['joint1', 'joint2'])"
    )


@pytest.mark.parametrize("key", ["robots.0.modules.payload.params.mass", "robots.0.payload.mass"])
def test_set_reaches_a_standard_robots_plant_parameters(key, capsys):
    assert main(["validate", str(PAPER), "--set", f"{key}=3"]) == 0
    config = load_experiment(PAPER, [f"{key}=3"])
    model = robot_model(config.robots[0])
    assert model.body_mass[RobotReadout.from_model(model).payload_body] == pytest.approx(3.0)
    other = robot_model(config.robots[1])  # the other one written out as it was, its payload untouched
    assert other.body_mass[RobotReadout.from_model(other).payload_body] == pytest.approx(6.8)


def test_validate_checks_every_config_kind(tmp_path, capsys):
    shipped = {
        "configs/paper.yaml": "valid experiment config: 2 robot(s) × 5 controller(s), 60 s at 200 Hz control, 1 ms physics",
        "configs/paper_handtuned.yaml": "valid experiment config: 2 robot(s) × 5 controller(s), 60 s at 100 Hz control, 1 ms "
        "physics",
        "configs/sweeps/payload.yaml": "valid sweep config: 11 points over 1 axis(es)",
        "configs/stability/case_a.yaml": "valid stability config: stability case case_a of kind siso",
        "configs/robustness/example_1a.yaml": "valid robustness config: FunctionExample example_1a",
    }
    for name, expected in shipped.items():
        path = configs_dir() / name.removeprefix("configs/")
        assert main(["validate", str(path)]) == 0
        assert capsys.readouterr().out == f"{path}: {expected}\n"
    (tmp_path / "log.csv").write_text("t,q_joint1,q_joint2,tau_joint1,tau_joint2\n0,0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0,0\n")
    identify = _write(
        tmp_path,
        {
            "name": "id",
            "robot": "parallel",
            "parameters": [{"key": "joints.*.friction", "low": 0, "high": 5}],
            "recordings": [{"path": "log.csv"}],
        },
        "identify.yaml",
    )
    assert main(["validate", str(identify)]) == 0
    assert capsys.readouterr().out == f"{identify}: valid identify config: 2 parameter(s) from 1 recording(s), 3 samples of joints joint1, joint2\n"
    (tmp_path / "log.csv").unlink()
    (line,) = _errors(capsys, ["validate", str(identify)])
    assert line == f"mrrsim validate: {tmp_path / 'log.csv'}: no such recording"
    robot = configs_dir() / "robots" / "parallel.yaml"
    (line,) = _errors(capsys, ["validate", str(robot)])
    assert line.startswith(f"mrrsim validate: {robot}: cannot tell which kind of config this is from its keys")
    assert main(["validate", str(robot), "--kind", "stability"]) == 2
    assert "is not a stability case" in capsys.readouterr().err


def test_validate_warns_of_a_population_larger_than_the_budget(capsys):
    tune = configs_dir() / "tune" / "paper.yaml"
    assert main(["validate", str(tune), "--set", "budget=4", "--set", "held_out.seeds=[99]"]) == 0
    out = capsys.readouterr()
    assert out.out.startswith(f"{tune}: valid tune config: 5 controller(s) tuned, budget 4 each")
    assert out.err == (
        "warning: sampler.population = 10 is more than the 3 evaluations that budget = 4 leaves after the hand-tuned "
        "start: each controller gets one partial generation, so cmaes never learns from a whole one (raise budget "
        "to at least 11, or lower sampler.population)\n"
    )
    assert main(["validate", str(tune), "--set", "budget=11", "--set", "held_out.seeds=[99]"]) == 0
    assert capsys.readouterr().err == ""


def test_robots_and_controllers_choose_a_subset_by_label(tmp_path, capsys):
    argv = ["run", str(PAPER), "--set", "sim.duration=0.2", "--no-record", "--no-figures", "--quiet"]
    assert main([*argv, "--logs", str(tmp_path), "--robots", "perpendicular", "--controllers", "IT2 varying"]) == 0
    out = capsys.readouterr()
    assert "**perpendicular**" in out.out and "**parallel**" not in out.out
    rows = [line.split(" | ")[0] for line in out.out.splitlines() if line.startswith("| ") and "---" not in line]
    assert rows == ["| controller", "| PD", "| IT2 varying"]
    assert out.err == "note: PD runs too, as the baseline that PIm is measured against\n"
    assert _errors(capsys, [*argv, "--controllers", "IT2 varyin"]) == [
        "mrrsim run: --controllers IT2 varyin: no entry of controllers is called 'IT2 varyin' (did you mean 'IT2 "
        "varying'?); the config's controllers: PD, T1 fixed, T1 varying, IT2 fixed, IT2 varying"
    ]
    tune = str(configs_dir() / "tune" / "paper.yaml")
    (line,) = _errors(capsys, ["tune", tune, "--controllers", "IT2 fixd", "--out", str(tmp_path / "t")])
    assert line.startswith("mrrsim tune: --controllers IT2 fixd: no entry of controllers is called 'IT2 fixd' (did ")


def test_the_thesis_columns_only_where_the_run_is_the_thesiss():
    """The main job's robots are the thesis's; the hand-tuned suite (another world, the invented
    robot) and a standard robot swapped in (the invented one, labelled as the thesis's) are not."""
    assert thesis_robots(load_experiment(MAIN)) == {"parallel", "perpendicular"}
    assert thesis_robots(load_experiment(MAIN, ["sim.threads=1", "tuning.kp=120"])) == {"parallel", "perpendicular"}
    for changed in ("sim.duration=20", "sensor.noise_std_deg=0.01", "reference.frequency_hz=0.2", "window.start=5"):
        assert thesis_robots(load_experiment(MAIN, [changed])) == frozenset(), changed
    assert thesis_robots(load_experiment(MAIN, ["robots.0.payload.mass=3"])) == {"perpendicular"}
    assert thesis_robots(load_experiment(MAIN, ["robots=[parallel, perpendicular]"])) == frozenset()
    assert thesis_robots(load_experiment(PAPER)) == frozenset()


def test_the_tables_heading_gives_the_windows_end_in_seconds(tmp_path, capsys):
    argv = ["run", str(PAPER), "--set", "sim.duration=0.2", "--no-record", "--no-figures", "--quiet"]
    assert main([*argv, "--logs", str(tmp_path), "--robots", "parallel", "--controllers", "PD"]) == 0
    out = capsys.readouterr().out
    assert "**parallel**: MSE over t ∈ [0, 0.2) s; PIm against PD." in out and "Beside Table" not in out


def test_a_missing_key_that_takes_one_of_a_fixed_set_lists_them(tmp_path, capsys):
    path = _write(tmp_path, _paper(controllers=[{"name": "PD", "type": "pd"}, {"name": "X", "type": "fuzzy_fixed"}]))
    (line,) = _errors(capsys, ["validate", str(path)])
    assert line == f"mrrsim validate: {path}: controllers.1.sets: Field required (one of 'it2', 't1')"
