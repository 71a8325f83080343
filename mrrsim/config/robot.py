"""Robot configs: a robot description in YAML (modules, or an MJCF/URDF file with its drives), or
the ``robot:`` key of a larger config; the standard robots ship in ``configs/robots/``.

An entry of an experiment's ``robots:`` is a standard name, a path, or an inline description. A
string with a ``/`` or a ``.yaml``, ``.yml``, ``.xml``, ``.urdf`` or ``.xacro`` suffix is a path, relative to
the config that names it; anything else is a standard name. :func:`read_robot_files` reads every
such file into the config document as it is loaded, so that whatever runs the config later (a Dask
worker, a resumed sweep, the run's saved ``config.yaml``) sees the same robot.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Annotated, Any, Union

from pydantic import AfterValidator, Discriminator, Tag

from mrrsim.config.loading import ConfigError, read_yaml, validate
from mrrsim.resources import configs_dir
from mrrsim.registry import did_you_mean
from mrrsim.robot import ROBOT, FileRobot, Robot, RobotBuildError, RobotDescription
from mrrsim.robot.file_robot import checked_document, read_robot_file

STANDARD_ROBOTS = ("parallel", "perpendicular")
PATH_SUFFIXES = (".yaml", ".yml", ".xml", ".urdf", ".xacro")


@functools.cache
def standard_names() -> list[str]:
    """The robots shipped in ``configs/robots/``, by name (read once: every robot entry validated asks)."""
    return sorted(p.stem for p in (configs_dir() / "robots").glob("*.yaml"))


def _standard_name(name: str) -> str:
    if name not in standard_names():
        raise ValueError(
            f"unknown standard robot {name!r}{did_you_mean(name, standard_names())}; expected one of "
            f"{standard_names()}, or a path (with a / or a .yaml, .xml, .urdf or .xacro suffix)"
        )
    return name


RobotEntry = Annotated[
    Union[
        Annotated[str, AfterValidator(_standard_name), Tag("name")],
        Annotated[Robot, Tag("description")],
    ],
    Discriminator(lambda entry: "name" if isinstance(entry, str) else "description"),
]
"""An entry of ``robots:`` once its files are read in: a standard robot's name, or a description."""


def is_path(entry: str) -> bool:
    """Whether a ``robots:`` string is a path (else it is a standard robot's name)."""
    return "/" in entry or Path(entry).suffix.lower() in PATH_SUFFIXES


def robot_document(entry: Any, directory: Path) -> Any:
    """A ``robots:`` entry with its files read in: a path becomes the description it holds, and a
    description with ``file:`` but no ``xml:`` gets the file's text; a file robot is built once, so
    that a file that does not fit its description fails here, in one line. Anything else is
    returned as is."""
    if isinstance(entry, str) and is_path(entry):
        path = (directory / entry).resolve()
        if path.suffix.lower() in (".xml", ".urdf", ".xacro"):
            return checked_document(read_robot_file(path))
        data = read_yaml(path)
        if isinstance(data, dict) and isinstance(data.get("robot"), dict):
            data = data["robot"]
        return robot_document(data, path.parent)
    if isinstance(entry, dict) and isinstance(entry.get("file"), str):
        if "xml" not in entry:
            entry = {**entry, **read_robot_file((directory / entry["file"]).resolve(), entry.get("name"))}
            if isinstance(entry.get("package_paths"), dict):  # relative to the robot YAML, as file: is
                entry["package_paths"] = {k: str((directory / str(v)).resolve()) for k, v in entry["package_paths"].items()}
        return checked_document(entry)
    return entry


def read_robot_entry(entry: Any, directory: Path, where: str) -> Any:
    """:func:`robot_document`, its errors one :class:`ConfigError` line that starts with ``where``."""
    try:
        return robot_document(entry, directory)
    except (ConfigError, RobotBuildError) as err:
        raise ConfigError(f"{where}: {err}") from None


def read_robot_files(data: Any, directory: Path, source: str) -> Any:
    """``data`` (an experiment document) with each ``robots:`` entry's files read in, and each
    controller's ``model.robot``, in place.

    Parameters
    ----------
    data
        The experiment document.
    directory
        The directory that relative paths in it start from.
    source
        The document's name in errors.
    """
    robots = data.get("robots") if isinstance(data, dict) else None
    if isinstance(robots, list):
        for i, entry in enumerate(robots):
            robots[i] = read_robot_entry(entry, directory, f"{source}: robots.{i}")
    controllers = data.get("controllers") if isinstance(data, dict) else None
    for i, entry in enumerate(controllers if isinstance(controllers, list) else []):  # a model-based one's robot
        model = entry.get("model") if isinstance(entry, dict) else None
        if isinstance(model, dict) and model.get("robot") is not None:
            where = f"{source}: controllers.{i}.model.robot"
            model["robot"] = read_robot_entry(model["robot"], directory, where)
    return data


def inline_standard_robots(data: Any) -> Any:
    """``data`` with each standard robot name in ``robots:`` written out as its description (named
    as before), so that keys can reach its plant parameters; in place."""
    robots = data.get("robots") if isinstance(data, dict) else None
    if isinstance(robots, list):
        data["robots"] = [
            {**standard_robot(r).model_dump(mode="json"), "name": r} if isinstance(r, str) else r for r in robots
        ]
    return data


def load_robot(path: str | Path) -> RobotDescription | FileRobot:
    """The robot described by the file at ``path``: a robot YAML (top level, or under ``robot:``),
    an MJCF or a URDF file.

    Parameters
    ----------
    path
        A robot YAML, ``.xml`` (MJCF) or ``.urdf`` file.
    """
    try:
        document = robot_document(str(Path(path).resolve()), Path.cwd())  # absolute: always read as a path
    except RobotBuildError as err:
        raise ConfigError(str(err)) from None
    return validate(document, ROBOT, str(path))


def standard_robot(name: str) -> RobotDescription | FileRobot:
    """A robot shipped in ``configs/robots/<name>.yaml``: ``parallel``, ``perpendicular``, …

    Parameters
    ----------
    name
        The shipped robot's name.
    """
    try:
        _standard_name(name)
    except ValueError as err:
        raise ConfigError(str(err)) from None
    return load_robot(configs_dir() / "robots" / f"{name}.yaml")
