"""Robots by path: a module YAML, its exported MJCF and an equivalent URDF run the same trace;
bad robot files get one clear line; the plant-parameter keys reach every kind of robot."""

from __future__ import annotations

import shutil
from importlib import resources

import numpy as np
import pytest
import yaml

from mrrsim.config import ConfigError, load_experiment
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir, models_dir

PAPER = configs_dir() / "paper_handtuned.yaml"
SHORT = [
    "sim.duration=3",
    "sensor.noise_std_deg=0.01",
    "payload_changes=[{time: 1.5, mass: 3.0}]",
    "controllers=[{name: PD, type: pd}, {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}]",
]


def _experiment(tmp_path, robots: list, extra: list[str] = ()) -> object:
    data = yaml.safe_load(PAPER.read_text())
    data["robots"] = robots
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_experiment(path, [*SHORT, *extra])


def _traces(config) -> dict[tuple[str, str], np.ndarray]:
    return {(r.robot, r.controller): r.trace.q for r in run_suite(config, progress=False)}


def test_module_yaml_exported_mjcf_and_urdf_give_the_same_trace(tmp_path):
    """The parallel robot as modules, as models/mrr_parallel.xml (bit-identical) and as the URDF
    example with its drives in configs/robots/arm2.yaml (within 1e-9 rad), with noise and a
    payload change (which the file robots find through their payload body)."""
    shutil.copy(models_dir() / "mrr_parallel.xml", tmp_path / "exported.xml")
    shutil.copy(models_dir() / "arm2.urdf", tmp_path / "arm2.urdf")
    arm = yaml.safe_load((configs_dir() / "robots" / "arm2.yaml").read_text())
    arm["file"] = "arm2.urdf"
    (tmp_path / "arm2.yaml").write_text(yaml.safe_dump(arm))
    exported = {"file": "exported.xml", "name": "exported", "payload": {"body": "base/joint1/link1/joint2/link2/payload/payload"}}
    q = {}  # one robot per experiment: each run's noise is drawn by its place in the suite
    for robot in ("parallel", exported, "arm2.yaml"):
        q.update(_traces(_experiment(tmp_path, [robot])))
    for controller in ("PD", "IT2 varying"):
        module, mjcf, urdf = (q[(robot, controller)] for robot in ("parallel", "exported", "arm2"))
        assert np.ptp(module) > 1.0  # the arm really moves
        assert np.array_equal(module, mjcf)
        assert np.abs(module - urdf).max() <= 1e-9


def test_plant_keys_reach_module_and_file_robots_alike(tmp_path):
    """robots.*.joints.<joint>.friction and robots.*.payload.mass set the same plant on the module
    robot (the old modules.* key still works) and on the URDF robot."""
    shutil.copy(models_dir() / "arm2.urdf", tmp_path / "arm2.urdf")
    arm = yaml.safe_load((configs_dir() / "robots" / "arm2.yaml").read_text())
    arm["file"] = "arm2.urdf"
    data = yaml.safe_load(PAPER.read_text())
    new = ["robots.0.joints.joint1.friction=3.5", "robots.0.payload.mass=4.0",
           "robots.1.joints.shoulder.friction=3.5", "robots.1.payload.mass=4.0"]
    old = ["robots.0.modules.joint1.params.friction=3.5", "robots.0.modules.payload.params.mass=4.0"]
    from mrrsim.sweep.points import resolved_base  # standard robots written out, as sweeps see them

    data["robots"] = ["parallel", arm]
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump(data))
    from mrrsim.config import ExperimentConfig, validate
    from mrrsim.config.overrides import set_key

    def configured(keys):
        base = resolved_base(tmp_path / "exp.yaml", {})
        for k in [*SHORT[:2], *keys]:
            key, value = k.split("=", 1)
            set_key(base, key, yaml.safe_load(value))
        return validate(base, ExperimentConfig, "test")

    a, b = _traces(configured(new)), _traces(configured(old))
    default = _traces(configured([]))
    assert np.array_equal(a[("parallel", "PD")], b[("parallel", "PD")])
    assert np.abs(a[("parallel", "PD")] - default[("parallel", "PD")]).max() > 1e-4  # the keys changed the plant
    arm_moved = np.abs(a[("arm2", "PD")] - default[("arm2", "PD")]).max()
    assert arm_moved > 1e-4 and np.abs(a[("parallel", "PD")] - a[("arm2", "PD")]).max() < arm_moved / 10


URDF = """<robot name="one"><link name="base"/><link name="arm"><inertial><mass value="1"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" effort="{effort}" velocity="1"/></joint></robot>"""


@pytest.mark.parametrize(
    "files, robot, expected",
    [
        ({}, "missing.urdf", r"robots\.0: .*missing\.urdf: cannot read robot file: No such file"),
        ({"bad.xml": "<mujoco><worldbody><body></mujoco>"}, "bad.xml", r"bad\.xml: MuJoCo cannot read it: .*XML"),
        ({"one.urdf": URDF.format(effort=5)}, {"file": "one.urdf", "joints": [{"name": "k"}]},
         r"one\.urdf: joints\.0\.name: the file has no joint 'k' \(its hinge and slide joints: 'j'\)"),
        ({"still.urdf": '<robot name="s"><link name="a"/></robot>'}, "still.urdf", r"still\.urdf: no controllable joint: the file has no hinge"),
        ({"one.urdf": URDF.format(effort=5)}, {"file": "one.urdf", "joints": [{"name": "j"}], "payload": {"body": "tool"}},
         r"payload\.body: the file has no body 'tool'"),
    ],
)
def test_bad_robot_files_get_one_clear_line(tmp_path, files, robot, expected):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    with pytest.raises(ConfigError, match=expected) as err:
        _experiment(tmp_path, [robot])
    assert "\n" not in str(err.value) and "Traceback" not in str(err.value)


def test_run_with_a_bad_robot_file_prints_one_line_and_makes_no_run_directory(tmp_path, mrrsim_cli):
    data = yaml.safe_load(PAPER.read_text())
    data["robots"] = ["nowhere/arm.urdf"]
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump(data))
    done = mrrsim_cli("run", str(tmp_path / "exp.yaml"), "--logs", str(tmp_path / "logs"))
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "cannot read robot file" in done.stderr
    assert not (tmp_path / "logs").exists()


def test_shipped_robot_files_are_package_data():
    """CI installs without -e: the example URDF and its robot YAML ship inside the package
    (mrrsim.models and mrrsim.configs, which an editable install maps to the checkout's folders)."""
    assert (resources.files("mrrsim.models") / "arm2.urdf").is_file()
    assert (resources.files("mrrsim.configs") / "robots" / "arm2.yaml").is_file()
    import tomllib
    from pathlib import Path

    data = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    assert "*.urdf" in data["mrrsim.models"]


def test_a_robot_path_given_with_set_is_relative_to_the_working_directory(tmp_path, monkeypatch):
    (tmp_path / "here").mkdir()
    shutil.copy(models_dir() / "mrr_parallel.xml", tmp_path / "here" / "mine.xml")
    monkeypatch.chdir(tmp_path / "here")
    config = load_experiment(PAPER, ["robots=[parallel, mine.xml]"])
    assert [getattr(r, "name", r) for r in config.robots] == ["parallel", "mine"]
    assert config.robots[1].file == str(tmp_path / "here" / "mine.xml")
    with pytest.raises(ConfigError, match=r"robots\.1: .*nowhere\.urdf: cannot read robot file"):
        load_experiment(PAPER, ["robots=[parallel, nowhere.urdf]"])
