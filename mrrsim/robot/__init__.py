"""Robots assembled from modules or read from MJCF/URDF files: descriptions, building, model
readouts, link frames.

``MUJOCO_GL`` defaults to ``disable`` here: mrrsim uses dm_control only to compose MJCF, and
its import would otherwise try to open an X display for rendering.
"""

import os

os.environ.setdefault("MUJOCO_GL", "disable")

from mrrsim.robot.assembly import RobotBuildError, assemble, compile_xml, to_xml  # noqa: E402
from mrrsim.robot.description import Mount, RobotDescription  # noqa: E402
from mrrsim.robot.drive import DRIVE_UNITS, DriveParams  # noqa: E402
from mrrsim.robot.file_robot import FileJoint, FileRobot, PayloadBody  # noqa: E402
from mrrsim.robot.kinematics import link_frames  # noqa: E402
from mrrsim.robot.modules import MODULES  # noqa: E402
from mrrsim.robot.readout import JointReadout, RobotReadout  # noqa: E402
from mrrsim.robot.robots import ROBOT, Robot, build, parameter_table, robot_spec, write_model  # noqa: E402
from mrrsim.robot.scene import scene_xml  # noqa: E402

__all__ = [
    "DRIVE_UNITS",
    "MODULES",
    "ROBOT",
    "DriveParams",
    "FileJoint",
    "FileRobot",
    "PayloadBody",
    "Robot",
    "JointReadout",
    "Mount",
    "RobotBuildError",
    "RobotDescription",
    "RobotReadout",
    "assemble",
    "build",
    "compile_xml",
    "link_frames",
    "parameter_table",
    "robot_spec",
    "scene_xml",
    "to_xml",
    "write_model",
]
