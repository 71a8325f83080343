"""Foxglove's rules for what it can show, written from its documentation, independent of mrrsim.

- **JSON Schema.** Foxglove reads a channel's JSON Schema into its message definition and
  accepts a subset of it: an ``object`` with ``properties``; fields of a primitive type
  (``boolean``, ``integer``, ``number``, ``string``), of type ``object`` (read recursively), or of
  type ``array`` whose ``items`` are a primitive or an ``object``. An array of arrays has no
  message-definition form and is refused, as Foxglove Studio's parser words it:
  ``Unsupported type "array" for array item <field>``.
- **Message paths** (the Plot panel's ``/topic.field[0].sub``): a topic, then ``.field`` steps,
  each optionally followed by one index or slice in brackets; ``[0][4]`` (two brackets in a row) is
  a syntax error.
"""

from __future__ import annotations

import re
from typing import Any

PRIMITIVES = {"boolean", "integer", "number", "string"}


def schema_errors(schema: dict[str, Any]) -> list[str]:
    """Why Foxglove would refuse ``schema`` (empty: it parses)."""
    if schema.get("type") != "object" or not isinstance(schema.get("properties"), dict):
        return ["the root must be an object with properties"]
    return _object_errors(schema["properties"], "")


def _object_errors(properties: dict[str, Any], prefix: str) -> list[str]:
    errors = []
    for name, field in properties.items():
        where = prefix + name
        kind = field.get("type")
        if kind in PRIMITIVES:
            continue
        if kind == "object":
            errors += _object_errors(field.get("properties", {}), where + ".")
        elif kind == "array":
            items = field.get("items", {})
            if items.get("type") in PRIMITIVES:
                continue
            if items.get("type") == "object":
                errors += _object_errors(items.get("properties", {}), where + "[].")
            else:
                errors.append(f'Unsupported type "{items.get("type")}" for array item {where}')
        else:
            errors.append(f'Unsupported type "{kind}" for {where}')
    return errors


_STEP = r"\.[A-Za-z_][A-Za-z0-9_]*(?:\[(?:-?\d+|-?\d*:-?\d*)\])?"
PATH = re.compile(r"^/[A-Za-z0-9_/]+(?:" + _STEP + r")+$")


def resolve(path: str, messages: dict[str, Any]) -> Any:
    """The value a valid message path names in ``messages`` (topic → one decoded message)."""
    if not PATH.match(path):
        raise SyntaxError(f"not a Foxglove message path: {path}")
    topic, _, rest = path.partition(".")
    node = messages[topic]
    for step in rest.split("."):
        name, _, index = step.partition("[")
        node = node[name]
        if index:
            node = node[int(index.rstrip("]"))]
    return node
