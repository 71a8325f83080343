"""Where the shipped MJCF models and YAML configs live, in a checkout or an installed package."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def models_dir() -> Path:
    """The ``models/`` directory: module MJCF files and the generated standard robots."""
    return Path(str(files("mrrsim.models")))


def configs_dir() -> Path:
    """The ``configs/`` directory: experiment, robot, sweep and analysis configs."""
    return Path(str(files("mrrsim.configs")))
