"""A robot from an MJCF or URDF file: which of its joints are controlled, how they are driven.

The file's text is part of the description (``xml``), read once when the config is loaded, so
that every process that builds the robot (Dask workers, a resumed sweep, the run's saved
``config.yaml``) builds the same one. ``joints`` lists the controlled joints in control order,
each with the drive the file may lack (:class:`~mrrsim.robot.drive.DriveParams`: a URDF has no
actuators and no rotor inertia). Left out, it is every joint the file drives, in the order of its
actuators, or, where the file has no actuators (a URDF never has), every hinge and slide joint
(URDF revolute, continuous, prismatic) in file order. Every other joint is ``held`` (removed, so
its child body is welded at the joint's reference position) or left ``passive`` (free, with the
file's damping and friction). ``payload`` names the body that ``payload_changes`` and
``payload.mass`` act on.

A joint's torque limit (N·m, joint side) is ``joints.<i>.torque_limit`` where given, else the
file's (:func:`file_torque_limit`): the joint's ``actuatorfrcrange`` (what MuJoCo reads a URDF's
``<limit effort>`` into), else its actuator's ``forcerange`` times the gear, else a plain motor's
``ctrlrange`` times the gear. Meshes are found as :mod:`mrrsim.robot.meshes` says.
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
from mrrsim.robot.meshes import resolve_meshes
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
        min_length=1,
        description="controlled joints in order (omitted: every joint the file actuates, in its order; with no "
        "actuators in the file, every hinge and slide joint, in file order)",
    )
    other_joints: Literal["held", "passive"] = Field("held", description="joints not listed: held fixed, or passive")
    payload: PayloadBody | None = Field(None, description="the payload's body, for payload.mass and payload_changes")
    package_paths: dict[str, str] = Field(
        {},
        description="ROS package → its folder (relative to the robot YAML), for package:// mesh URIs; "
        "ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are searched after it",
    )


def read_robot_file(path: Path, name: str | None = None) -> dict[str, Any]:
    """The description document of the MJCF (``.xml``), URDF (``.urdf``) or xacro (``.xacro``,
    expanded by the ``xacro`` package into its URDF) file at ``path``, named ``name`` or after the
    file."""
    try:
        text = read_xacro(path) if path.suffix.lower() == ".xacro" else path.read_text()
    except OSError as err:
        raise RobotBuildError(f"{path}: cannot read robot file: {err.strerror}") from None
    stem = path.name.split(".")[0]
    if name is None:
        name = re.sub(r"\W", "_", stem)
        name = name if re.match(_NAME, name) else f"robot_{name}"
    urdf = path.suffix.lower() in (".urdf", ".xacro")
    return {"name": name, "file": str(path), "format": "urdf" if urdf else "mjcf", "xml": text}


def read_xacro(path: Path) -> str:
    """The URDF that xacro (the ``xacro`` package from PyPI, ROS's own, which needs no ROS) makes
    of ``path``. ``$(find pkg)`` needs ROS's package index: without it, one line says to run xacro
    in the ROS environment first."""
    try:
        import xacro
    except ImportError:
        raise RobotBuildError(
            f"{path}: reading xacro needs the xacro package (pip install xacro), or run it first: xacro {path.name} > {path.stem}"
        ) from None
    if not path.is_file():
        raise FileNotFoundError(2, "No such file or directory", str(path))
    try:
        return xacro.process_file(str(path)).toxml()
    except Exception as err:  # xacro's own errors (XacroException, a bad XML): one line
        text = " ".join(str(err).split())
        if "ament_index_python" in text:  # $(find pkg) asks ROS's package index
            raise RobotBuildError(
                f"{path}: xacro needs ROS for $(find …): run xacro where ROS is, xacro {path.name} > {path.stem}, "
                "and give that URDF"
            ) from None
        raise RobotBuildError(f"{path}: xacro cannot expand it: {text}") from None


def checked_document(document: dict[str, Any]) -> dict[str, Any]:
    """A file robot's document, its ``joints`` filled in if left out (every joint the file drives,
    in the order of its actuators), once it is known to build. A document that is not a valid
    :class:`FileRobot` for other reasons is returned for validation to report."""
    if not document.get("joints") and isinstance(document.get("xml"), str):
        probe = FileRobot.model_construct(**{"format": "mjcf", "file": "", **document})
        spec = _spec(probe)
        listed = list(_joint_actuators(spec)) or [j.name for j in spec.joints if j.type in _CONTROLLABLE]
        if not listed:
            raise _fail(probe, "no controllable joint: the file has no hinge or slide joint (URDF revolute, continuous or prismatic)")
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
    resolve_meshes(spec, Path(robot.file), robot.package_paths)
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


def _limited(flag: mujoco.mjtLimited, bounds: np.ndarray, spec: mujoco.MjSpec) -> bool:
    """Whether a range is in force: said so, or (MuJoCo's autolimits) given with flag auto."""
    if flag == mujoco.mjtLimited.mjLIMITED_AUTO:
        return spec.compiler.autolimits and bounds[0] < bounds[1]
    return flag == mujoco.mjtLimited.mjLIMITED_TRUE


def file_torque_limit(spec: mujoco.MjSpec, joint: mujoco.MjsJoint, actuator: mujoco.MjsActuator | None) -> float | None:
    """The torque limit the file states for ``joint``, N·m at the joint: its ``actuatorfrcrange``
    (a URDF's ``<limit effort>``), else ``actuator``'s ``forcerange`` × gear, else, for a plain
    motor (fixed gain 1, no bias), its ``ctrlrange`` × gear; the smallest magnitude of the range.
    None where the file states none."""

    def magnitude(bounds: np.ndarray) -> float:
        return float(min(abs(bounds[0]), abs(bounds[1])))

    if _limited(joint.actfrclimited, joint.actfrcrange, spec) and magnitude(joint.actfrcrange) > 0:
        return magnitude(joint.actfrcrange)
    if actuator is None:
        return None
    gear = abs(float(actuator.gear[0]))
    if _limited(actuator.forcelimited, actuator.forcerange, spec) and magnitude(actuator.forcerange) > 0:
        return gear * magnitude(actuator.forcerange)
    motor = (
        actuator.gaintype == mujoco.mjtGain.mjGAIN_FIXED
        and actuator.gainprm[0] == 1.0
        and actuator.biastype == mujoco.mjtBias.mjBIAS_NONE
    )
    if motor and _limited(actuator.ctrllimited, actuator.ctrlrange, spec) and magnitude(actuator.ctrlrange) > 0:
        return gear * magnitude(actuator.ctrlrange)
    return None


def _no_torque_limit(robot: FileRobot, joint: str) -> RobotBuildError:
    """The missing limit named, with the key and file it goes in, and a two-line example."""
    name = Path(robot.file).name
    joints = ", ".join(f"{{name: {j.name}, torque_limit: 20.0}}" for j in robot.joints)
    return _fail(
        robot,
        f"joint {joint!r} has no torque limit in the file (none of URDF <limit effort>, MJCF actuatorfrcrange, "
        f"its actuator's forcerange or gear × ctrlrange); give joints.<i>.torque_limit, N·m, in a robot YAML "
        f"beside the file, run as robots: [that YAML]:\n  file: {name}\n  joints: [{joints}]",
    )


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
        limit = joint.torque_limit or file_torque_limit(spec, mjs_joint, found[0] if found else None)
        if limit is None:
            raise _no_torque_limit(robot, joint.name)
        apply_drive(mjs_joint, actuator, joint.model_copy(update={"torque_limit": limit}))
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
