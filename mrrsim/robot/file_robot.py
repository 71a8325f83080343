"""A robot from an MJCF or URDF file: which of its joints are controlled, how they are driven.

The file's text is part of the description (``xml``), read once when the config is loaded, so
that every process that builds the robot (Dask workers, a resumed sweep, the run's saved
``config.yaml``) builds the same one. ``joints`` lists the controlled joints in control order,
each with the drive the file may lack (:class:`~mrrsim.robot.drive.DriveParams`: a URDF has no
actuators and no rotor inertia); left out, it is every joint the file drives, in the order of
its actuators. Every other joint is ``held`` (removed, so its child body is welded at
the joint's reference position) or left ``passive`` (free, with the file's damping and friction).
``payload`` names the body that ``payload_changes`` and ``payload.mass`` act on.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Literal

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from mrrsim.robot.assembly import RobotBuildError
from mrrsim.robot.drive import DriveParams, apply_drive
from mrrsim.robot.metadata import read_metadata, write_metadata

_NAME = r"^[A-Za-z][A-Za-z0-9_]*$"
_CONTROLLABLE = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)
#: Keeps a URDF's visual geometry (for drawing; it never collides) and its fixed links as bodies
#: (a payload link stays addressable), where the file does not say otherwise.
_URDF_COMPILER = '<mujoco><compiler discardvisual="false" fusestatic="false"/></mujoco>'


class FileJoint(DriveParams):
    """One controlled joint of a file robot and its drive."""

    name: str = Field(min_length=1, description="the joint's name in the file")


class PayloadBody(BaseModel):
    """The body that carries the payload."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    body: str = Field(min_length=1, description="the body's name in the file (a URDF link)")
    mass: float | None = Field(None, gt=0, description="its mass, kg; None keeps the file's (inertia scales with it)")


class FileRobot(BaseModel):
    """A robot read from an MJCF or URDF file."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str = Field(pattern=_NAME, description="names the robot in tables and recordings")
    file: str = Field(description="the file it was read from (provenance; ``xml`` is what is built)")
    format: Literal["mjcf", "urdf"] = Field(description="the file's format, from its suffix")
    xml: str = Field(repr=False, description="the file's text, read at load")
    joints: list[FileJoint] = Field(
        min_length=1, description="controlled joints in order (omitted: every joint the file actuates, in its order)"
    )
    other_joints: Literal["held", "passive"] = Field("held", description="joints not listed: held fixed, or passive")
    payload: PayloadBody | None = Field(None, description="the payload's body, for payload.mass and payload_changes")


def read_robot_file(path: Path, name: str | None = None) -> dict[str, Any]:
    """The description document of the MJCF (``.xml``) or URDF (``.urdf``) file at ``path``,
    named ``name`` or after the file."""
    try:
        text = path.read_text()
    except OSError as err:
        raise RobotBuildError(f"{path}: cannot read robot file: {err.strerror}") from None
    if name is None:
        name = re.sub(r"\W", "_", path.stem)
        name = name if re.match(_NAME, name) else f"robot_{name}"
    return {"name": name, "file": str(path), "format": "urdf" if path.suffix.lower() == ".urdf" else "mjcf", "xml": text}


def checked_document(document: dict[str, Any]) -> dict[str, Any]:
    """A file robot's document, its ``joints`` filled in if left out (every joint the file drives,
    in the order of its actuators), once it is known to build. A document that is not a valid
    :class:`FileRobot` for other reasons is returned for validation to report."""
    if not document.get("joints") and isinstance(document.get("xml"), str):
        probe = FileRobot.model_construct(**{"format": "mjcf", "file": "", **document})
        listed = list(_joint_actuators(_spec(probe)))  # in the order of their actuators
        if not listed:
            raise _fail(probe, "no controllable joint: the file has no joint actuators; name the joints to control under joints:")
        document = {**document, "joints": [{"name": n} for n in listed]}
    try:
        robot = FileRobot.model_validate(document)
    except ValueError:
        return document
    build_file(robot)
    return document


def _fail(robot: FileRobot, message: str) -> RobotBuildError:
    return RobotBuildError(f"{robot.file}: {message}")


def _spec(robot: FileRobot) -> mujoco.MjSpec:
    text = robot.xml
    if robot.format == "urdf" and "<mujoco" not in text:
        text = re.sub(r"(<robot\b[^>]*>)", lambda m: m.group(1) + _URDF_COMPILER, text, count=1)
    try:
        spec = mujoco.MjSpec.from_string(text)
    except ValueError as err:
        raise _fail(robot, f"MuJoCo cannot read it: {' '.join(str(err).split())}") from None
    if robot.format == "urdf":  # URDF has no <option>: integrate as mrrsim's module robots do
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    return spec


def _joint_actuators(spec: mujoco.MjSpec) -> dict[str, list[mujoco.MjsActuator]]:
    out: dict[str, list[mujoco.MjsActuator]] = {}
    for actuator in spec.actuators:
        if actuator.trntype == mujoco.mjtTrn.mjTRN_JOINT:
            out.setdefault(actuator.target, []).append(actuator)
    return out


def _check_joints(robot: FileRobot, spec: mujoco.MjSpec, actuators) -> None:
    joints = {j.name: j for j in spec.joints}
    for i, joint in enumerate(robot.joints):
        if joint.name not in joints:
            known = ", ".join(repr(n) for n in joints if joints[n].type in _CONTROLLABLE) or "none"
            raise _fail(robot, f"joints.{i}.name: the file has no joint {joint.name!r} (its hinge and slide joints: {known})")
        if joints[joint.name].type not in _CONTROLLABLE:
            raise _fail(robot, f"joints.{i}.name: joint {joint.name!r} is not a hinge or slide joint, so it cannot be driven")
        if len(actuators.get(joint.name, [])) > 1:
            raise _fail(robot, f"joints.{i}.name: joint {joint.name!r} has {len(actuators[joint.name])} actuators; mrrsim drives a joint with one")
    if len({j.name for j in robot.joints}) != len(robot.joints):
        raise _fail(robot, "joints: a joint is listed twice")


def _payload_per_kg(robot: FileRobot, spec: mujoco.MjSpec) -> tuple[str, np.ndarray] | None:
    """The payload body's name and its principal inertia per kg, after ``payload.mass`` is applied."""
    if robot.payload is None:
        return None
    name = robot.payload.body
    body = spec.body(name)
    if body is None:
        raise _fail(robot, f"payload.body: the file has no body {name!r}")
    model = spec.compile()
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    mass = float(model.body_mass[b])
    try:  # a model mrrsim exported says it (exactly as it was built)
        _, exported = read_metadata(model)
    except ValueError:
        exported = None
    if exported is not None and exported[0] == name:
        per_kg = exported[1]
    elif mass > 0:
        per_kg = model.body_inertia[b] / mass
    else:
        raise _fail(robot, f"payload.body: body {name!r} has no mass in the file, so its inertia per kg is unknown")
    if robot.payload.mass is not None:
        set_payload(body, model, robot.payload.mass, per_kg)
    return name, per_kg


def set_payload(body: mujoco.MjsBody, model: mujoco.MjModel, mass: float, per_kg: np.ndarray) -> None:
    """Give a spec's ``body`` an explicit inertial of ``mass`` kg and principal inertia
    ``per_kg``·mass, kg·m², in the inertial frame ``model`` (compiled from that spec) gives it; the
    explicit inertial replaces its geoms' masses."""
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body.name)
    body.explicitinertial = True
    body.fullinertia = np.full(6, np.nan)
    body.ialt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT
    body.mass = mass
    body.inertia = per_kg * mass
    body.ipos = model.body_ipos[b].copy()
    body.iquat = model.body_iquat[b].copy()
    for geom in body.geoms:
        geom.mass, geom.density = 0.0, 0.0


def file_spec(robot: FileRobot) -> mujoco.MjSpec:
    """The spec of ``robot``: its controlled joints driven as described, the others held or passive.

    Raises :class:`~mrrsim.robot.assembly.RobotBuildError`, one line naming the file, for anything
    that does not fit.
    """
    spec = _spec(robot)
    actuators = _joint_actuators(spec)
    _check_joints(robot, spec, actuators)
    controlled = robot.joints
    listed = {j.name for j in controlled}
    for joint in list(spec.joints):
        if joint.name in listed:
            continue
        for actuator in actuators.pop(joint.name, []):
            spec.delete(actuator)
        if robot.other_joints == "held":
            spec.delete(joint)
    for joint in controlled:
        mjs_joint = spec.joint(joint.name)
        found = actuators.get(joint.name)
        actuator = found[0] if found else spec.add_actuator(target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if not found:
            actuator.name = f"{joint.name}_motor"
        apply_drive(mjs_joint, actuator, joint)
        if mjs_joint.actfrclimited == mujoco.mjtLimited.mjLIMITED_FALSE or mjs_joint.actfrcrange[1] <= 0:
            raise _fail(robot, f"joint {joint.name!r} has no torque limit in the file; give joints.<i>.torque_limit")
    payload = _payload_per_kg(robot, spec)
    write_metadata(spec, [j.name for j in controlled], payload)
    return spec


def build_file(robot: FileRobot) -> tuple[mujoco.MjModel, str]:
    """Compile :func:`file_spec`: the model, and its MJCF text (MuJoCo's export, which rounds some
    values: the model is compiled from the spec, not from the text)."""
    spec = file_spec(robot)
    try:
        model = spec.compile()
    except ValueError as err:
        raise _fail(robot, f"MuJoCo cannot compile it: {' '.join(str(err).split())}") from None
    return model, spec.to_xml()
