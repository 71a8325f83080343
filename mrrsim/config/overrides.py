"""``--set dotted.key=value`` overrides, applied to the raw YAML before validation."""

from __future__ import annotations

from typing import Any

import yaml

from mrrsim.config.loading import ConfigError


def apply_override(data: Any, assignment: str) -> Any:
    """``data`` with ``assignment`` (``sim.duration=20``, ``controllers.2.engine=km``) applied.

    The value is read as YAML (``20`` is a number, ``[1, 2]`` a list, ``null`` None). Keys
    missing from a mapping are added; list indices must exist.
    """
    key, sep, text = assignment.partition("=")
    if not sep or not key:
        raise ConfigError(f"--set {assignment!r}: expected dotted.key=value")
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"--set {assignment!r}: value is not valid YAML: {err}") from None
    parts = key.split(".")
    node = data
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"--set {key}: {where} is not an index of a list of {len(node)}")
            index: Any = int(part)
        elif isinstance(node, dict):
            index = part
            if not last and index not in node:
                node[index] = {}
        else:
            raise ConfigError(f"--set {key}: {'.'.join(parts[:depth]) or 'the config'} is not a mapping or list")
        if last:
            node[index] = value
        else:
            node = node[index]
    return data
