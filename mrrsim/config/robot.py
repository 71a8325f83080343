"""Robot configs: a :class:`~mrrsim.robot.RobotDescription` in YAML, or the ``robot:`` key of a
larger config; the standard robots ship in ``configs/robots/``."""

from __future__ import annotations

from pathlib import Path

from mrrsim.config.loading import ConfigError, load
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotDescription

STANDARD_ROBOTS = ("parallel", "perpendicular")


def load_robot(path: str | Path) -> RobotDescription:
    """The robot described by the YAML file at ``path`` (top level, or under ``robot:``)."""
    return load(path, RobotDescription, key="robot")


def standard_robot(name: str) -> RobotDescription:
    """A robot shipped in ``configs/robots/<name>.yaml``: ``parallel``, ``perpendicular``, …"""
    path = configs_dir() / "robots" / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in (configs_dir() / "robots").glob("*.yaml"))
        raise ConfigError(f"unknown standard robot {name!r}; expected one of {known}")
    return load_robot(path)
