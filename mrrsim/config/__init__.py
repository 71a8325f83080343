"""Config files: pydantic schemas loaded from YAML, with errors that name the file and key."""

from mrrsim.config.loading import ConfigError, load, read_yaml, validate
from mrrsim.config.robot import load_robot, standard_robot

__all__ = ["ConfigError", "load", "load_robot", "read_yaml", "standard_robot", "validate"]
