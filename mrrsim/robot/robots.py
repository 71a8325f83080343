"""Every kind of robot a config can name: assembled from modules, or read from an MJCF or URDF file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Union

import mujoco
from pydantic import Discriminator, Tag, TypeAdapter

from mrrsim.robot.assembly import build_modules, module_table, to_xml
from mrrsim.robot.description import RobotDescription
from mrrsim.robot.drive import DRIVE_UNITS, drive_values
from mrrsim.robot.file_robot import FileRobot, build_file, file_spec
from mrrsim.robot.readout import RobotReadout
from mrrsim.robot.scene import scene_xml


#: The union's tags, which pydantic puts in an error's location (config errors leave them out).
MODULE_ROBOT, FILE_ROBOT = "module robot", "file robot"


def _kind(value: Any) -> str:
    if isinstance(value, FileRobot) or (isinstance(value, dict) and "file" in value):
        return FILE_ROBOT
    return MODULE_ROBOT


Robot = Annotated[
    Union[Annotated[RobotDescription, Tag(MODULE_ROBOT)], Annotated[FileRobot, Tag(FILE_ROBOT)]],
    Discriminator(_kind),
]
"""A robot description: ``modules:`` (a :class:`RobotDescription`) or ``file:`` (a :class:`FileRobot`)."""
ROBOT = TypeAdapter(Robot)
"""Validates a :data:`Robot` (from Python data or JSON)."""


def robot_spec(robot: RobotDescription | FileRobot) -> mujoco.MjSpec:
    """The MjSpec that :func:`build` compiles (to edit and compile again, as identification does).

    Parameters
    ----------
    robot
        A robot from modules, or from a file.
    """
    return file_spec(robot) if isinstance(robot, FileRobot) else mujoco.MjSpec.from_string(to_xml(robot))


def build(robot: RobotDescription | FileRobot) -> tuple[mujoco.MjModel, str]:
    """Compile a robot of either kind: the MuJoCo model and its MJCF text.

    Parameters
    ----------
    robot
        A robot from modules, or from a file.
    """
    if isinstance(robot, FileRobot):
        return build_file(robot)
    return build_modules(robot)


def parameter_table(robot: RobotDescription | FileRobot) -> list[tuple[str, str, str, float, str]]:
    """(instance or joint, module kind or ``joint``, parameter, value, unit) of every parameter in force:
    each module's after overrides; for a file robot, each controlled joint's drive and the payload.

    Parameters
    ----------
    robot
        A robot from modules, or from a file.
    """
    if isinstance(robot, RobotDescription):
        return module_table(robot)
    model, _ = build_file(robot)
    readout = RobotReadout.from_model(model)
    rows = [
        (j.module, "joint", key, value, DRIVE_UNITS[key])
        for j in readout.joints
        for key, value in drive_values(model, j.joint_id, j.actuator_id).items()
    ]
    if readout.payload_body is not None:
        rows.append((robot.payload.body, "payload", "mass", float(model.body_mass[readout.payload_body]), "kg"))
    return rows


def write_model(robot: RobotDescription | FileRobot, directory: Path) -> tuple[Path, Path]:
    """Write ``<name>.xml`` and its viewing scene ``<name>_scene.xml`` into ``directory``.

    The model is compiled first, so nothing is written for a robot MuJoCo rejects.

    Parameters
    ----------
    robot
        A robot from modules, or from a file.
    directory
        Where to write (created if missing).
    """
    _, xml = build(robot)
    directory.mkdir(parents=True, exist_ok=True)
    model_path = directory / f"{robot.name}.xml"
    scene_path = directory / f"{robot.name}_scene.xml"
    model_path.write_text(xml)
    scene_path.write_text(scene_xml(robot.name, model_path.name))
    return model_path, scene_path
