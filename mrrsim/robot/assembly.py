"""Assemble a :class:`RobotDescription` into MJCF with ``dm_control.mjcf``, and compile it.

Each module instance is a fresh copy of its ``models/modules/<kind>.xml`` with the instance's
overrides applied, attached at its parent's ``mount_out`` site (or the world). PyMJCF
namespaces every element by the chain of instances above it (``joint1/link1/joint2/hinge``);
:mod:`mrrsim.robot.readout` turns those names back into per-module readouts. The XML is
exported and compiled with ``mujoco.MjModel``; dm_control's ``Physics`` is not used, since it
fails on MuJoCo 4.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from dm_control import mjcf

from mrrsim.resources import models_dir
from mrrsim.robot.description import RobotDescription
from mrrsim.robot.modules import MODULES, ModuleParams
from mrrsim.robot.scene import scene_xml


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
    """The robot's root MJCF element, and each instance's part (for reading parameters back)."""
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
    return root, parts


def to_xml(description: RobotDescription) -> str:
    """The assembled robot as one MJCF document."""
    root, _ = assemble(description)
    return root.to_xml_string(precision=12)


def compile_xml(xml: str, name: str) -> mujoco.MjModel:
    """Compile MJCF text, turning MuJoCo's error into a :class:`RobotBuildError`."""
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as err:
        raise RobotBuildError(f"MuJoCo rejected robot {name!r}: {err}") from None


def build(description: RobotDescription) -> tuple[mujoco.MjModel, str]:
    """Assemble, export and compile: the MuJoCo model and its XML."""
    xml = to_xml(description)
    return compile_xml(xml, description.name), xml


def parameter_table(description: RobotDescription) -> list[tuple[str, str, str, float, str]]:
    """(instance, module kind, parameter, value, unit) for every module, after overrides."""
    _, parts = assemble(description)
    return [
        (spec.name, spec.module, name, value, unit)
        for spec in description.modules
        for name, value, unit in MODULES[spec.module].table(parts[spec.name])
    ]


def write_model(description: RobotDescription, directory: Path) -> tuple[Path, Path]:
    """Write ``<name>.xml`` and its viewing scene ``<name>_scene.xml`` into ``directory``.

    The model is compiled first, so nothing is written for a robot MuJoCo rejects.
    """
    _, xml = build(description)
    directory.mkdir(parents=True, exist_ok=True)
    model_path = directory / f"{description.name}.xml"
    scene_path = directory / f"{description.name}_scene.xml"
    model_path.write_text(xml)
    scene_path.write_text(scene_xml(description.name, model_path.name))
    return model_path, scene_path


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
