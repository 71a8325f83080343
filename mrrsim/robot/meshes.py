"""A robot file's mesh files found where ROS and MuJoCo users keep them.

A URDF from a ROS description package names its meshes ``package://<package>/<path>`` (or
``file:///<absolute path>``); an MJCF names them relative to its own folder (and ``meshdir``).
:func:`resolve_meshes` rewrites every mesh of a parsed spec to an absolute path, looking a package
up in, in order: the robot YAML's ``package_paths`` (package → folder), ``ROS_PACKAGE_PATH`` (each
root, a package its folder ``<root>/<package>``, the root itself, or any folder below it whose
``package.xml`` names it) and ``AMENT_PREFIX_PATH`` (``<prefix>/share/<package>``, ROS 2's layout).

A mesh that cannot be found is dropped with one :class:`RobotFileWarning` where only visual geoms
use it (they never collide and carry no mass: the picture loses it, the dynamics do not); where a
collision geom, or a geom that gives its body mass, uses it, it is a
:class:`~mrrsim.robot.assembly.RobotBuildError` naming the mesh and where it was looked for.
"""

from __future__ import annotations

import os
import re
import warnings
from collections.abc import Mapping
from pathlib import Path

import mujoco

from mrrsim.robot.assembly import RobotBuildError


class RobotFileWarning(UserWarning):
    """Something of a robot file mrrsim left out (a visual mesh it cannot find)."""


def package_folder(package: str, package_paths: Mapping[str, str]) -> Path | None:
    """The folder of ROS package ``package``: ``package_paths``, then ``ROS_PACKAGE_PATH``, then
    ``AMENT_PREFIX_PATH``; None if none holds it."""
    if package in package_paths:
        return Path(package_paths[package])
    for root in filter(None, os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep)):
        root = Path(root)
        for folder in (root / package, root):
            if folder.name == package and folder.is_dir():
                return folder
        for manifest in sorted(root.rglob("package.xml")) if root.is_dir() else ():
            if re.search(rf"<name>\s*{re.escape(package)}\s*</name>", manifest.read_text(errors="replace")):
                return manifest.parent
    for prefix in filter(None, os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)):
        if (Path(prefix) / "share" / package).is_dir():
            return Path(prefix) / "share" / package
    return None


def mesh_path(uri: str, folder: Path, package_paths: Mapping[str, str]) -> tuple[Path | None, str]:
    """Where the mesh ``uri`` of a file in ``folder`` lies (None if it is not there), and where it
    was looked for, for messages."""
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://") :].partition("/")
        root = package_folder(package, package_paths)
        if root is None:
            return None, f"package {package!r} is in neither package_paths nor ROS_PACKAGE_PATH nor AMENT_PREFIX_PATH"
        path = root / rest
    elif uri.startswith("file://"):
        path = Path(uri[len("file://") :])
    else:
        path = folder / uri
    return (path if path.is_file() else None), f"looked for {path}"


def _visual(geom: mujoco.MjsGeom) -> bool:
    """A geom for the picture only: it never collides and gives its body no mass."""
    drawn = geom.contype == 0 and geom.conaffinity == 0
    massless = geom.parent.explicitinertial or geom.mass == 0 or geom.density == 0
    return drawn and massless


def resolve_meshes(spec: mujoco.MjSpec, file: Path, package_paths: Mapping[str, str]) -> None:
    """Point every mesh of ``spec`` (parsed from ``file``) at its absolute path; drop a visual
    mesh that is not found, with one warning, and refuse any other (see the module docstring)."""
    folder = file.parent / spec.meshdir if spec.meshdir else file.parent
    users: dict[str, list[mujoco.MjsGeom]] = {}
    for geom in spec.geoms:
        if geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            users.setdefault(geom.meshname, []).append(geom)
    for mesh in list(spec.meshes):
        if not mesh.file:
            continue  # vertices given inline
        path, where = mesh_path(mesh.file, folder, package_paths)
        if path is not None:
            mesh.file = str(path.resolve())
            continue
        uri, geoms = mesh.file, users.get(mesh.name, [])
        if not all(_visual(g) for g in geoms):
            raise RobotBuildError(
                f"{file}: mesh {uri!r} not found ({where}), and a collision geom uses it; give the package's "
                "folder under package_paths: in the robot YAML (package: folder), or set ROS_PACKAGE_PATH"
            )
        for geom in geoms:
            spec.delete(geom)
        spec.delete(mesh)
        warnings.warn(
            f"{file.name}: visual mesh {uri!r} not found ({where}); it is left out of the picture "
            "(package_paths: in the robot YAML, or ROS_PACKAGE_PATH, finds it)",
            RobotFileWarning,
            stacklevel=2,
        )
    spec.meshdir = ""
