"""YAML loading and pydantic validation whose errors name the file and the key."""

from __future__ import annotations

import re

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, TypeAdapter, ValidationError

from mrrsim.config.messages import message, relevant

M = TypeVar("M", bound=BaseModel)


class ConfigError(ValueError):
    """A config that cannot be read or does not validate; the message names file and key."""


def read_yaml(path: str | Path) -> Any:
    """The parsed YAML document at ``path``.

    Parameters
    ----------
    path
        A YAML file.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ConfigError(f"{path}: cannot read config: {err.strerror}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        raise ConfigError(f"{where}: invalid YAML: {getattr(err, 'problem', None) or err}") from None


def _key(path: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def validate(data: Any, schema: type[M] | TypeAdapter, source: str, prefix: tuple[Any, ...] = ()) -> M:
    """``schema`` (a model, or a TypeAdapter of a union of them) validated from ``data``; every error
    line reads ``source: key.path: message``, the key path as the user wrote it
    (:mod:`mrrsim.config.messages`).

    Parameters
    ----------
    data
        The document (parsed YAML).
    schema
        A pydantic model, or a TypeAdapter of a union of them.
    source
        The document's name in error lines (its file).
    prefix
        The key path of ``data`` inside its file, for error lines.
    """
    try:
        return schema.validate_python(data) if isinstance(schema, TypeAdapter) else schema.model_validate(data)
    except ValidationError as err:
        lines = []
        root = schema._type if isinstance(schema, TypeAdapter) else schema
        found = [(e, *message(e, root, data, path)) for e, path in relevant(err.errors(), data)]
        # a misspelt key is one mistake, not two: its "unknown key (did you mean 'k'?)" stands for
        # the "k: Field required" beside it
        meant = {
            path[:-1] + (m.group(1),)
            for e, path, text in found
            if e["type"] == "extra_forbidden" and (m := re.search(r"did you mean '([^']+)'", text))
        }
        for e, path, text in found:
            if e["type"] == "missing" and path in meant:
                continue
            shown = repr(e["input"])
            # A whole section (or document) as input says nothing the message does not: leave it out.
            got = (
                "" if e["type"] == "missing" or isinstance(e["input"], dict) or len(shown) > 200 else f" (got {shown})"
            )
            line = f"{source}: {_key(prefix + path)}: {text}{got}"
            if line not in lines:  # two members of a union can say the same
                lines.append(line)
        raise ConfigError("\n".join(lines)) from None


def load(path: str | Path, schema: type[M], key: str | None = None) -> M:
    """Read ``path`` and validate it as ``schema``; with ``key``, validate that sub-document,
    or the whole document when it has no such key.

    Parameters
    ----------
    path
        A YAML file.
    schema
        The pydantic model to validate it as.
    key
        A top-level key whose sub-document is validated; None: the whole document.
    """
    data = read_yaml(path)
    if key is not None and isinstance(data, dict) and key in data:
        return validate(data[key], schema, str(path), (key,))
    return validate(data, schema, str(path))
