"""Robots assembled from modules: generated files, overrides, a third robot, bad input, the CLI."""

from __future__ import annotations

import textwrap

import mujoco
import numpy as np
import pytest

from mrrsim.config import ConfigError, load_robot, standard_robot
from mrrsim.config.robot import STANDARD_ROBOTS
from mrrsim.resources import configs_dir, models_dir
from mrrsim.robot import (
    RobotBuildError,
    RobotDescription,
    RobotReadout,
    build,
    parameter_table,
    write_model,
)


@pytest.mark.parametrize("name", STANDARD_ROBOTS)
def test_committed_models_equal_regenerated_ones(name, tmp_path):
    """models/mrr_<name>.xml and its scene are what scripts/build_models.py writes today."""
    model_path, scene_path = write_model(standard_robot(name), tmp_path)
    for path in (model_path, scene_path):
        committed = models_dir() / path.name
        assert committed.read_text() == path.read_text(), f"{committed} is stale: run scripts/build_models.py"


@pytest.mark.parametrize("name", STANDARD_ROBOTS)
def test_scene_loads_with_floor_light_and_camera(name):
    """The scene includes the robot file and adds a floor, a light and a camera."""
    model = mujoco.MjModel.from_xml_path(str(models_dir() / f"mrr_{name}_scene.xml"))
    assert model.ncam == 1 and model.nlight >= 1 and model.nu == 2
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor") >= 0


def _with(description: RobotDescription, instance: str, **params) -> RobotDescription:
    data = description.model_dump()
    for module in data["modules"]:
        if module["name"] == instance:
            module["params"].update(params)
    return RobotDescription.model_validate(data)


def test_overrides_reach_the_compiled_model():
    """Every overridable parameter lands in the MuJoCo model where the physics reads it."""
    base = standard_robot("perpendicular")
    d = _with(base, "joint2", gear_ratio=120.0, rotor_inertia=2e-5, damping=3.0, friction=0.5, torque_limit=60.0)
    d = _with(d, "link2", length=0.5, mass=2.0)
    d = _with(d, "payload", mass=3.0)
    model, _ = build(d)
    robot = RobotReadout.from_model(model)
    j2 = robot.joints[1]
    assert j2.gear == 120.0 and model.actuator_armature[j2.actuator_id] == pytest.approx(2e-5)
    assert model.dof_damping[j2.dof_adr] == 3.0 and model.dof_frictionloss[j2.dof_adr] == 0.5
    assert j2.torque_limit == 60.0 and j2.motor_torque_limit == pytest.approx(60.0 / 120.0)
    assert robot.joints[0].gear == 100.0  # joint 1 untouched
    # Hand gravity torque at q = 0 with the new link and payload: g·(2.0·0.25 + 3.0·0.5).
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert data.qfrc_bias[j2.dof_adr] == pytest.approx(-9.81 * (2.0 * 0.25 + 3.0 * 0.5))


def test_parameter_table_reports_overrides():
    """`mrrsim model`'s table reads the values back from the assembled MJCF."""
    rows = {(r[0], r[2]): r[3] for r in parameter_table(_with(standard_robot("parallel"), "joint1", gear_ratio=50.0))}
    assert rows[("joint1", "gear_ratio")] == 50.0
    assert rows[("joint1", "motor_torque_limit")] == pytest.approx(80.0 / 50.0)
    assert rows[("joint1", "reflected_inertia")] == pytest.approx(50.0**2 * 3.7e-5)
    assert rows[("payload", "mass")] == 6.8


def test_zero_payload_means_no_payload():
    """A payload mass of 0 is allowed: the arm then carries nothing."""
    model, _ = build(_with(standard_robot("perpendicular"), "payload", mass=0.0))
    assert mujoco.mj_getTotalmass(model) == pytest.approx(22.6 - 6.8)


def test_third_robot_from_config_alone():
    """configs/robots/three_joint.yaml: three joints, the last horizontal, with no code for it."""
    model, _ = build(load_robot(configs_dir() / "robots" / "three_joint.yaml"))
    robot = RobotReadout.from_model(model)
    assert [j.module for j in robot.joints] == ["joint1", "joint2", "joint3"]
    assert [j.gear for j in robot.joints] == [160.0, 100.0, 100.0]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    axes = [data.xaxis[j.joint_id] for j in robot.joints]
    np.testing.assert_allclose(axes[0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(axes[1], [0, 0, 1], atol=1e-12)
    assert abs(axes[2][2]) < 1e-12
    assert mujoco.mj_getTotalmass(model) == pytest.approx(10 + 3 * 1.9 + 1.3 + 1.0 + 0.6 + 2.0)


def test_mount_rotation_matrix_equals_euler():
    """A mount given as a rotation matrix builds the same robot as the equivalent Euler angles."""
    data = standard_robot("perpendicular").model_dump()
    data["modules"][3]["mount"] = {"rotation": [[1, 0, 0], [0, 0, 1], [0, -1, 0]]}
    a, _ = build(RobotDescription.model_validate(data))
    b, _ = build(standard_robot("perpendicular"))
    da, db = mujoco.MjData(a), mujoco.MjData(b)
    mujoco.mj_forward(a, da)
    mujoco.mj_forward(b, db)
    np.testing.assert_allclose(da.xaxis, db.xaxis, atol=1e-12)
    np.testing.assert_allclose(da.xipos, db.xipos, atol=1e-12)


def _config(tmp_path, body: str):
    path = tmp_path / "robot.yaml"
    path.write_text(textwrap.dedent(body))
    return path


@pytest.mark.parametrize(
    "module_line, message",
    [
        ("{name: g, module: gripper}", "modules.1: unknown robot module 'gripper'; registered: "),
        (
            "{name: p, module: payload, params: {mass: -1}}",
            "modules.1.params.mass: Input should be greater than or equal to 0",
        ),
        (
            "{name: j, module: joint, params: {gear_ratio: 0}}",
            "modules.1.params.gear_ratio: Input should be greater than 0",
        ),
        ("{name: l, module: link, params: {mass: 0}}", "modules.1.params.mass: Input should be greater than 0"),
        (
            "{name: j, module: joint, mount: {rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}}",
            "modules.1.mount: rotation must be orthonormal",
        ),
        ("{name: j, module: joint, params: {gear: 3}}", "modules.1.params.gear: unknown key (did you mean 'gear_ratio'?)"),
        ("{name: j, module: joint, parent: arm}", "'arm' is not a module listed before"),
        ("{name: base, module: joint}", "'base' is used twice"),
    ],
)
def test_bad_descriptions_name_file_field_and_expectation(tmp_path, module_line, message):
    """Bad input is refused before any model is built, naming the file, the key and what was expected."""
    path = _config(tmp_path, f"name: r\nmodules:\n  - {{name: base, module: base}}\n  - {module_line}\n")
    with pytest.raises(ConfigError) as err:
        load_robot(path)
    assert str(path) in str(err.value) and message in str(err.value)


def test_payload_has_no_output_interface(tmp_path):
    path = _config(tmp_path, "name: r\nmodules:\n  - {name: p, module: payload}\n  - {name: l, module: link}\n")
    with pytest.raises(ConfigError, match="'p' is a payload, which has no output interface"):
        load_robot(path)


def test_yaml_syntax_error_names_line(tmp_path):
    path = _config(tmp_path, "name: r\nmodules: [\n")
    with pytest.raises(ConfigError, match=r"robot\.yaml:3:1: invalid YAML"):
        load_robot(path)


def test_mujoco_rejection_is_a_clear_error_and_writes_nothing(tmp_path):
    """A value that passes validation but MuJoCo refuses (a moving body of 1e-300 kg) comes back
    as RobotBuildError naming the robot and MuJoCo's element, and no file is written."""
    d = RobotDescription.model_validate(
        {"name": "r", "modules": [{"name": "j", "module": "joint", "params": {"output_mass": 1e-300}}]}
    )
    with pytest.raises(RobotBuildError, match=r"MuJoCo rejected robot 'r'.*mjMINVAL\s+Element name 'j/output'"):
        write_model(d, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_mrrsim_model_command(tmp_path, mrrsim_cli):
    """`mrrsim model CONFIG` writes the MJCF and scene and prints the parameter table."""
    out = mrrsim_cli("model", str(configs_dir() / "robots" / "perpendicular.yaml"), "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    assert "joint2     joint    gear_ratio" in out.stdout and "payload    payload  mass" in out.stdout
    assert mujoco.MjModel.from_xml_path(str(tmp_path / "mrr_perpendicular_scene.xml")).nu == 2
    bad = _config(tmp_path, "name: r\nmodules:\n  - {name: g, module: gripper}\n")
    out = mrrsim_cli("model", str(bad))
    assert out.returncode == 2 and "modules.0: unknown robot module 'gripper'" in out.stderr


def test_models_readme_table_matches_module_files():
    """models/README.md lists the values the module files really hold."""
    table = {}
    for line in (models_dir() / "README.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 5 and cells[0] in ("joint", "link", "payload", "base"):
            table[(cells[0], cells[1])] = float(cells[2])
    defaults = RobotDescription.model_validate(
        {"name": "r", "modules": [{"name": k, "module": k} for k in ("base", "joint", "link", "payload")]}
    )
    actual = {
        (kind, name): value for _, kind, name, value, _ in parameter_table(defaults) if name != "reflected_inertia"
    }
    assert table == pytest.approx(actual)


def test_plant_keys_fold_into_the_modules_and_name_what_is_wrong():
    """joints.<instance>.<key> and payload.mass set the modules' params (the shared key scheme);
    an unknown joint or a payload key on a robot without a payload module says which."""
    base = standard_robot("parallel").model_dump(mode="json")
    folded = RobotDescription.model_validate({**base, "joints": {"joint2": {"friction": 3.5}}, "payload": {"mass": 4.0}})
    params = {m.name: m.params for m in folded.modules}
    assert params["joint2"].friction == 3.5 and params["payload"].mass == 4.0 and params["joint1"].friction is None
    with pytest.raises(ValueError, match=r"joints\.joint9: the robot has no joint module named 'joint9' \(its joint modules: \['joint1', 'joint2'\]\)"):
        RobotDescription.model_validate({**base, "joints": {"joint9": {"friction": 1.0}}})
    bare = {**base, "modules": [m for m in base["modules"] if m["module"] != "payload"]}
    with pytest.raises(ValueError, match=r"payload: expected \{mass: kg\}, on a robot with a payload module"):
        RobotDescription.model_validate({**bare, "payload": {"mass": 1.0}})
