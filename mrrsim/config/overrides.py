"""``--set dotted.key=value`` overrides and ``--robots`` / ``--controllers`` subsets, applied to the
raw YAML before validation."""

from __future__ import annotations

import copy
from typing import Any, Sequence

import yaml

from mrrsim.config.loading import ConfigError
from mrrsim.registry import did_you_mean


def apply_override(data: Any, assignment: str) -> Any:
    """``data`` with ``assignment`` (``sim.duration=20``, ``controllers.2.engine=km``) applied.

    The value is read as YAML (``20`` is a number, ``[1, 2]`` a list, ``null`` None); the key
    as :func:`set_key` reads it.

    Parameters
    ----------
    data
        A config document (parsed YAML).
    assignment
        ``key=value``, as ``--set`` takes it.
    """
    key, sep, text = assignment.partition("=")
    if not sep or not key:
        raise ConfigError(f"--set {assignment!r}: expected dotted.key=value")
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise ConfigError(f"--set {assignment!r}: value is not valid YAML: {err}") from None
    return set_key(data, key, value, "--set ")


def set_key(data: Any, key: str, value: Any, what: str = "") -> Any:
    """``data`` with the dotted ``key`` set to ``value`` (a copy at each place), in place.

    Keys missing from a mapping are added. A list is entered by an index that exists
    (``controllers.2``), by ``*`` (every element: ``robots.*.modules.payload.params.mass``) or
    by the ``name`` of an element (``controllers.IT2 fixed.sets``). ``what`` prefixes errors.
    """
    parts = key.split(".")
    if not key or any(not p for p in parts):
        raise ConfigError(f"{what}{key!r}: expected a dotted key such as sim.duration")

    def enter(node: Any, depth: int) -> None:
        part, last = parts[depth], depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if part == "*":
                places: list[Any] = list(range(len(node)))
            elif part.isdigit():
                if int(part) >= len(node):
                    raise ConfigError(f"{what}{key}: {where} is not an index of a list of {len(node)}")
                places = [int(part)]
            else:
                places = [i for i, item in enumerate(node) if isinstance(item, dict) and item.get("name") == part]
                if not places:
                    raise ConfigError(f"{what}{key}: no element of {'.'.join(parts[:depth])} is named {part!r}")
        elif isinstance(node, dict):
            if not last and node.get(part) is None:
                node[part] = {}
            places = [part]
        else:
            raise ConfigError(f"{what}{key}: {'.'.join(parts[:depth]) or 'the config'} is not a mapping or list")
        for place in places:
            if last:
                node[place] = copy.deepcopy(value)
            else:
                enter(node[place], depth + 1)

    enter(data, 0)
    return data


def labels_of(entry: Any) -> tuple[str, ...]:
    """What an entry of a list is called by: a string itself, a mapping its ``name`` (and ``label``)."""
    if isinstance(entry, dict):
        return tuple(str(entry[k]) for k in ("name", "label") if entry.get(k))
    return (str(entry),)


def select(data: Any, key: str, names: Sequence[str], flag: str) -> Any:
    """``data`` with the list at ``key`` cut to the entries called ``names`` (in the config's order),
    in place; a name that no entry has is an error that offers the closest and lists them all."""
    entries = data.get(key) if isinstance(data, dict) else None
    if not isinstance(entries, list):
        raise ConfigError(f"{flag}: the config has no list of {key}")
    known = [label for entry in entries for label in labels_of(entry)]
    for name in names:
        if name not in known:
            raise ConfigError(
                f"{flag} {name}: no entry of {key} is called {name!r}{did_you_mean(name, known)}; "
                f"the config's {key}: {', '.join(known)}"
            )
    data[key] = [e for e in entries if set(labels_of(e)) & set(names)]
    return data
