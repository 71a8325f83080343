"""Assemble a :class:`RobotDescription` into MJCF with ``dm_control.mjcf``, and compile it.

Each module instance is a fresh copy of its ``models/modules/<kind>.xml`` with the instance's
overrides applied, attached at its parent's ``mount_out`` site (or the world). PyMJCF
namespaces every element by the chain of instances above it (``joint1/link1/joint2/hinge``);
:mod:`mrrsim.robot.readout` turns those names back into per-module readouts. The XML is
exported and compiled with ``mujoco.MjModel``; dm_control's ``Physics`` is not used, since it
fails on MuJoCo 4.
"""

from __future__ import annotations

import mujoco
import numpy as np
from dm_control import mjcf

from mrrsim.resources import models_dir
from mrrsim.robot.description import RobotDescription
from mrrsim.robot.metadata import entries
from mrrsim.robot.modules import MODULES, ModuleParams


class RobotBuildError(ValueError):
    """MuJoCo rejected an assembled robot; the message names the robot and MuJoCo's element."""


def load_part(kind_name: str, instance: str, params: ModuleParams | None = None) -> mjcf.RootElement:
    """A fresh copy of module ``kind_name`` named ``instance``, with ``params`` applied."""
    kind = MODULES[kind_name]
    part = mjcf.from_path(str(models_dir() / "modules" / kind.xml))
    part.model = instance
    kind.apply(part, params if params is not None else kind.params())
    return part


def assemble(description: RobotDescription) -> tuple[mjcf.RootElement, dict[str, mjcf.RootElement]]:
    """The robot's root MJCF element, and each instance's part (for reading parameters back).

    Parameters
    ----------
    description
        The robot's modules and mounts.
    """
    root = mjcf.RootElement(model=description.name)
    root.compiler.angle = "radian"
    root.option.timestep = description.timestep
    root.option.integrator = "implicitfast"
    parts: dict[str, mjcf.RootElement] = {}
    for i, spec in enumerate(description.modules):
        part = load_part(spec.module, spec.name, spec.params)
        parent = description.parent_of(i)
        if parent == "world":
            frame = root.worldbody.attach(part)
            site_pos, site_rot = np.zeros(3), np.eye(3)
        else:
            site = parts[parent].find("site", "mount_out")
            frame = site.attach(part)
            site_pos = np.asarray(site.pos if site.pos is not None else np.zeros(3), dtype=float)
            site_rot = _rotation(site.quat)
        frame.pos = site_pos + site_rot @ np.asarray(spec.mount.offset)
        frame.quat = _quaternion(site_rot @ spec.mount.matrix())
        parts[spec.name] = part
    for kind, name, data in entries(_controlled(description, parts), _payload(description, parts)):
        root.custom.add(kind, name=name, data=data)
    return root, parts


def _controlled(description: RobotDescription, parts: dict[str, mjcf.RootElement]) -> list[str]:
    """The joint modules' hinges, in module order: the controlled joints."""
    return [
        parts[s.name].find("joint", "hinge").full_identifier for s in description.modules if s.module == "joint"
    ]


def _payload(description: RobotDescription, parts: dict[str, mjcf.RootElement]) -> tuple[str, np.ndarray] | None:
    """The first payload module's body and its box's principal inertia per kg (any mass, also 0)."""
    spec = next((s for s in description.modules if s.module == "payload"), None)
    if spec is None:
        return None
    geom = parts[spec.name].find("geom", "mass")
    a, b, c = (2 * np.asarray(geom.size, dtype=float)) ** 2
    return geom.parent.full_identifier, np.array([b + c, a + c, a + b]) / 12.0


def to_xml(description: RobotDescription) -> str:
    """The assembled robot as one MJCF document.

    Parameters
    ----------
    description
        The robot's modules and mounts.
    """
    root, _ = assemble(description)
    return root.to_xml_string(precision=12)


def compile_xml(xml: str, name: str) -> mujoco.MjModel:
    """Compile MJCF text, turning MuJoCo's error into a :class:`RobotBuildError`.

    Parameters
    ----------
    xml
        The MJCF text.
    name
        The robot's name, for the error.
    """
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as err:
        raise RobotBuildError(f"MuJoCo rejected robot {name!r}: {err}") from None


def build_modules(description: RobotDescription) -> tuple[mujoco.MjModel, str]:
    """Assemble, export and compile: the MuJoCo model and its XML."""
    xml = to_xml(description)
    return compile_xml(xml, description.name), xml


def module_table(description: RobotDescription) -> list[tuple[str, str, str, float, str]]:
    """(instance, module kind, parameter, value, unit) for every module, after overrides."""
    _, parts = assemble(description)
    return [
        (spec.name, spec.module, name, value, unit)
        for spec in description.modules
        for name, value, unit in MODULES[spec.module].table(parts[spec.name])
    ]


def _rotation(quat) -> np.ndarray:
    if quat is None:
        return np.eye(3)
    q = np.asarray(quat, dtype=float)
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, q / np.linalg.norm(q))
    return r.reshape(3, 3)


def _quaternion(rot: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, rot.ravel())
    return q
