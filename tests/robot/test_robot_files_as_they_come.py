"""Robot files as users have them: a bare URDF or MJCF runs with the stated defaults (its actuated
joints, or every hinge and slide joint in file order; the file's torque limit), a file that lacks
a limit is told the key, the file and an example that works, ``package://`` meshes are found
through ``package_paths:`` and ``ROS_PACKAGE_PATH`` (or a visual one dropped with a warning), and
``.urdf.xacro`` is expanded by xacro. Oracles: MuJoCo compiling the same file text itself, the
hand-computed limits, and MuJoCo's own actuator force on a separate ``MjData``."""

from __future__ import annotations

import struct
import sys
import warnings

import mujoco
import numpy as np
import pytest
import yaml

from mrrsim.config import ConfigError, load_experiment
from mrrsim.experiment import run_suite
from mrrsim.robot import build
from mrrsim.robot.meshes import RobotFileWarning

INERTIAL = '<inertial><mass value="{m}"/><inertia ixx="0.02" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>'
URDF = f"""<robot name="myarm">
<link name="base"/>
<link name="upper">{INERTIAL.format(m=1.0)}{{visual}}{{collision}}</link>
<link name="fore">{INERTIAL.format(m=0.8)}</link>
<link name="tool">{INERTIAL.format(m=0.2)}</link>
<link name="slider">{INERTIAL.format(m=0.1)}</link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3" effort="{{effort}}" velocity="3"/></joint>
<joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
  <limit effort="12" velocity="3"/></joint>
<joint name="flange" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0.25 0 0"/></joint>
<joint name="extend" type="prismatic"><parent link="tool"/><child link="slider"/><axis xyz="1 0 0"/>
  <limit lower="0" upper="0.1" effort="30" velocity="1"/></joint>
</robot>"""
MESH = "package://myarm_description/meshes/upper.stl"
VISUAL = f'<visual><geometry><mesh filename="{MESH}"/></geometry></visual>'
COLLISION = f'<collision><geometry><mesh filename="{MESH}"/></geometry></collision>'

MJCF = """<mujoco><worldbody><body name="upper"><joint name="shoulder" axis="0 0 1"/>
<geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
<body name="fore" pos="0.3 0 0"><joint name="elbow" axis="0 0 1" {elbow}/><geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.02"/>
</body></body></worldbody><actuator>{actuators}</actuator></mujoco>"""

EXPERIMENT = {
    "name": "mine",
    "sim": {"duration": 0.5},
    "reference": {"kind": "sine", "amplitude_deg": 10.0, "frequency_hz": 0.5},
    "tuning": {"kp": 20.0, "kd": 2.0, "m": 0.45, "n": 0.55, "fuzzy_gain": 1.0, "e_range_deg": 2.0, "e_dot_range_deg_s": 10.0},
    "controllers": [{"name": "PD", "type": "pd"}],
}


def _load(tmp_path, robot):
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump({**EXPERIMENT, "robots": [robot]}))
    return load_experiment(tmp_path / "exp.yaml")


def _stl(path):
    """A binary STL tetrahedron (4 faces)."""
    faces = np.array(
        [[[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0]], [[0, 0, 0], [0, 0.05, 0], [0, 0, 0.05]],
         [[0, 0, 0], [0, 0, 0.05], [0.05, 0, 0]], [[0.05, 0, 0], [0, 0, 0.05], [0, 0.05, 0]]], dtype=np.float32,
    )  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(faces)))
        for face in faces:
            f.write(struct.pack("<3f", 0, 0, 0) + face.tobytes() + b"\0\0")


def _urdf(tmp_path, effort=20, visual="", collision=""):
    (tmp_path / "myarm.urdf").write_text(URDF.format(effort=effort, visual=visual, collision=collision))
    return "myarm.urdf"


def _joint_limits(model):
    return {model.joint(j).name: model.jnt_actfrcrange[j, 1] for j in range(model.njnt)}


def test_a_bare_urdf_runs_every_revolute_continuous_and_prismatic_joint_in_file_order(tmp_path):
    config = _load(tmp_path, _urdf(tmp_path))
    (robot,) = config.robots
    assert [j.name for j in robot.joints] == ["shoulder", "elbow", "extend"]  # the fixed flange is no joint
    model = build(robot)[0]
    # the limits are the file's <limit effort>, as MuJoCo reads the same text itself
    own = mujoco.MjModel.from_xml_string((tmp_path / "myarm.urdf").read_text())
    assert _joint_limits(model) == pytest.approx({"shoulder": 20.0, "elbow": 12.0, "extend": 30.0})
    assert _joint_limits(model) == pytest.approx(_joint_limits(own))
    (run,) = run_suite(config, progress=False)
    assert run.failure is None and np.ptp(run.trace.q[:, 0]) > np.deg2rad(5)  # it tracks the 10° sine


@pytest.mark.parametrize(
    "elbow, actuators, limit",
    [  # the elbow's limit, N·m at the joint: hand-computed from what the file says
        ("", '<motor joint="shoulder" gear="100" ctrlrange="-0.4 0.4"/><motor joint="elbow" gear="50" ctrlrange="-0.2 0.3"/>', 10.0),
        ("", '<motor joint="shoulder" gear="100" ctrlrange="-0.4 0.4"/><motor joint="elbow" gear="50" forcerange="-0.1 0.1"/>', 5.0),
        ('actuatorfrcrange="-7 7"', '<motor joint="shoulder" gear="100" ctrlrange="-0.4 0.4"/><motor joint="elbow" gear="50" ctrlrange="-1 1"/>', 7.0),
    ],
)
def test_a_bare_mjcf_drives_its_actuated_joints_at_the_limit_its_file_states(tmp_path, elbow, actuators, limit):
    (tmp_path / "arm.xml").write_text(MJCF.format(elbow=elbow, actuators=actuators))
    (robot,) = _load(tmp_path, "arm.xml").robots
    model = build(robot)[0]
    assert _joint_limits(model) == pytest.approx({"shoulder": 40.0, "elbow": limit})  # 100 × 0.4 for the shoulder
    data = mujoco.MjData(model)  # MuJoCo's own force for a command far past the limit
    data.ctrl[:] = 1e6
    mujoco.mj_forward(model, data)
    assert data.qfrc_actuator == pytest.approx([40.0, limit])


def test_a_file_without_a_torque_limit_is_told_the_key_the_file_and_an_example_that_runs(tmp_path):
    _urdf(tmp_path, effort=0)
    with pytest.raises(ConfigError) as err:
        _load(tmp_path, "myarm.urdf")
    first, *example = str(err.value).split("\n")
    assert "myarm.urdf: joint 'shoulder' has no torque limit" in first and "joints.<i>.torque_limit" in first
    assert len(example) == 2 and "Traceback" not in str(err.value)
    (tmp_path / "arm.yaml").write_text("\n".join(example))  # the example, as the message gives it
    (robot,) = _load(tmp_path, "arm.yaml").robots
    assert _joint_limits(build(robot)[0]) == pytest.approx({"shoulder": 20.0, "elbow": 20.0, "extend": 20.0})


def test_no_controllable_joint_says_which_joints_count(tmp_path):
    (tmp_path / "still.urdf").write_text('<robot name="s"><link name="a"/></robot>')
    with pytest.raises(ConfigError, match=r"still\.urdf: no controllable joint: .*revolute, continuous or prismatic"):
        _load(tmp_path, "still.urdf")


def _mesh_count(config):
    model = build(config.robots[0])[0]
    return model.nmesh, (int(model.mesh_vertnum[0]) if model.nmesh else 0)


def test_package_meshes_are_found_through_package_paths_and_ros_package_path(tmp_path, monkeypatch):
    _stl(tmp_path / "ws" / "src" / "myarm_description" / "meshes" / "upper.stl")
    (tmp_path / "ws" / "src" / "myarm_description" / "package.xml").write_text("<package><name>myarm_description</name></package>")
    _urdf(tmp_path, visual=VISUAL, collision=COLLISION)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    robot = {"file": "myarm.urdf", "package_paths": {"myarm_description": "ws/src/myarm_description"}}
    assert _mesh_count(_load(tmp_path, robot)) == (1, 4)  # the tetrahedron's 4 vertices, visual and collision
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))  # found by its package.xml below the root
    assert _mesh_count(_load(tmp_path, "myarm.urdf")) == (1, 4)


def test_an_unfound_visual_mesh_is_dropped_with_one_warning_and_a_collision_mesh_is_an_error(tmp_path, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    _urdf(tmp_path, visual=VISUAL)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        config = _load(tmp_path, "myarm.urdf")
        assert _mesh_count(config) == (0, 0)
        (run,) = run_suite(config, progress=False)  # the dynamics do not need the picture
    assert run.failure is None
    messages = {str(w.message) for w in caught if w.category is RobotFileWarning}
    assert len(messages) == 1 and MESH in messages.pop()
    _urdf(tmp_path, collision=COLLISION)
    with pytest.raises(ConfigError, match=rf"mesh '{MESH}' not found .* a collision geom uses it; .*package_paths") as err:
        _load(tmp_path, "myarm.urdf")
    assert "\n" not in str(err.value)


def test_the_cli_prints_the_dropped_mesh_as_one_warning_line_and_no_traceback(tmp_path, mrrsim_cli, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    _urdf(tmp_path, visual=VISUAL)
    done = mrrsim_cli("model", str(tmp_path / "myarm.urdf"), "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    assert done.stderr.splitlines() == [
        f"warning: myarm.urdf: visual mesh '{MESH}' not found (package 'myarm_description' is in neither package_paths "
        "nor ROS_PACKAGE_PATH nor AMENT_PREFIX_PATH); it is left out of the picture (package_paths: in the robot YAML, "
        "or ROS_PACKAGE_PATH, finds it)"
    ]
    assert "3 controlled joints" in done.stdout


XACRO = """<?xml version="1.0"?>
<robot name="myarm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="effort" value="15"/>
  <xacro:macro name="part" params="name">
    <link name="${name}">""" + INERTIAL.format(m=1.0) + """</link>
  </xacro:macro>
  <link name="base"/><xacro:part name="upper"/><xacro:part name="fore"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="${effort}" velocity="3"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="${effort * 2 / 3}" velocity="3"/></joint>
</robot>"""


def test_a_urdf_xacro_is_expanded_by_xacro(tmp_path):
    (tmp_path / "myarm.urdf.xacro").write_text(XACRO)
    (robot,) = _load(tmp_path, "myarm.urdf.xacro").robots
    assert robot.name == "myarm" and robot.format == "urdf"
    assert _joint_limits(build(robot)[0]) == pytest.approx({"shoulder": 15.0, "elbow": 10.0})


def test_without_xacro_a_xacro_robot_says_how_to_read_it(tmp_path, monkeypatch):
    (tmp_path / "myarm.urdf.xacro").write_text(XACRO)
    monkeypatch.setitem(sys.modules, "xacro", None)  # import xacro raises ImportError, as on a machine without it
    with pytest.raises(ConfigError, match=r"needs the xacro package \(pip install xacro\), or run it first: xacro myarm\.urdf\.xacro > myarm\.urdf"):
        _load(tmp_path, "myarm.urdf.xacro")


def test_a_xacro_that_finds_a_ros_package_says_to_run_xacro_where_ros_is(tmp_path):
    (tmp_path / "myarm.urdf.xacro").write_text(
        '<robot name="a" xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:include filename="$(find myarm_description)/urdf/parts.xacro"/><link name="base"/></robot>'
    )
    with pytest.raises(ConfigError, match=r"xacro needs ROS for \$\(find …\): run xacro where ROS is, xacro myarm\.urdf\.xacro > myarm\.urdf"):
        _load(tmp_path, "myarm.urdf.xacro")
