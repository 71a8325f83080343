"""What a config's validation error says: the key path the user wrote (no union tags pydantic adds),
its message without pydantic's "Value error, " prefix, and a "did you mean" for an unknown key or
a value outside a fixed set."""

from __future__ import annotations

import re
import types
import typing
from typing import Any

from pydantic import BaseModel

from mrrsim.registry import did_you_mean


def _walk(data: Any, loc: tuple[Any, ...], missing: bool) -> tuple[tuple[Any, ...], bool]:
    """The parts of ``loc`` that are keys or indices of ``data``, in order (the key path the user
    wrote: what pydantic inserts for a union, a member's tag or type, ``str``, ``tagged-union[…]``, is
    left out; the last part is kept where the error is a ``missing`` key), and whether a part was
    left out."""
    path: list[Any] = []
    skipped = False
    node = data
    for i, part in enumerate(loc):
        if isinstance(node, dict) and part in node:
            path.append(part)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            path.append(part)
            node = node[part]
        elif missing and i == len(loc) - 1 and isinstance(node, dict):
            path.append(part)
        else:
            skipped = True
    return tuple(path), skipped


def relevant(errors: list[dict[str, Any]], data: Any) -> list[tuple[dict[str, Any], tuple[Any, ...]]]:
    """Each error with its user key path, less the union members that did not apply: an error of the
    wrong type (``string_type``, ``dict_type``, …) in one member of a union, where another member's
    error lies deeper under the same key (that member was the one meant)."""
    walked = [(e, *_walk(data, tuple(e["loc"]), e["type"] == "missing")) for e in errors]
    paths = [path for _, path, _ in walked]

    def mismatch(e: dict[str, Any], path: tuple[Any, ...], skipped: bool) -> bool:
        deeper = any(len(p) > len(path) and p[: len(path)] == path for p in paths)
        return skipped and e["type"].endswith("_type") and deeper

    return [(e, path) for e, path, skipped in walked if not mismatch(e, path, skipped)]


def _members(annotation: Any) -> list[Any]:
    """The alternatives of an annotation, with Annotated and Optional taken off."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(annotation) for m in _members(a)]
    return [annotation]


def _subclasses(model: type[BaseModel]) -> list[type[BaseModel]]:
    out = [model]
    for sub in model.__subclasses__():
        out += _subclasses(sub)
    return out


def _literal_match(model: type[BaseModel], node: dict[str, Any]) -> tuple[int, int]:
    """How many Literal fields of ``model`` (a union's tag: ``type``, ``kind``, ``module``) ``node``
    gives one of their values, and minus how many it gives another."""
    matched = missed = 0
    for name, field in model.model_fields.items():
        if typing.get_origin(field.annotation) is typing.Literal and name in node:
            if node[name] in typing.get_args(field.annotation):
                matched += 1
            else:
                missed -= 1
    return matched, missed


def _model_for(annotation: Any, node: Any) -> type[BaseModel] | None:
    """Which model of ``annotation`` (or of its subclasses: a registry's entries) validated the
    mapping ``node``: the one its tag names, else the one that knows most of its keys."""
    if not isinstance(node, dict):
        return None
    candidates = [
        c for m in _members(annotation) if isinstance(m, type) and issubclass(m, BaseModel) for c in _subclasses(m)
    ]
    if not candidates:
        return None

    def score(model: type[BaseModel]) -> tuple[int, int, int]:
        return *_literal_match(model, node), sum(k in _keys(model) for k in node)

    return max(candidates, key=score)


def _keys(model: type[BaseModel]) -> set[str]:
    return {f.alias or n for n, f in model.model_fields.items()}


def _inner(annotation: Any, part: Any) -> Any:
    """The annotation of element ``part`` of a list, tuple or mapping annotation."""
    for member in _members(annotation):
        origin, args = typing.get_origin(member), typing.get_args(member)
        if origin in (list, tuple) and args and isinstance(part, int):
            return args[0]
        if origin is dict and len(args) == 2:
            return args[1]
    return None


def _field(model: type[BaseModel], key: Any) -> Any:
    """The field of ``model`` the user writes as ``key`` (its alias, else its name); None if none."""
    return next((f for n, f in model.model_fields.items() if (f.alias or n) == key), None)


def _model_at(schema: Any, data: Any, path: tuple[Any, ...]) -> type[BaseModel] | None:
    """The model that holds the last part of ``path`` (a key of it); None if unknown."""
    annotation, node = schema, data
    for part in path[:-1]:
        model = _model_for(annotation, node)
        if model is not None:
            field = _field(model, part)
            if field is None:
                return None
            annotation = field.annotation
        else:
            annotation = _inner(annotation, part)
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            return None
    return _model_for(annotation, node)


def allowed_keys(schema: Any, data: Any, path: tuple[Any, ...]) -> set[str]:
    """The keys the model at ``path`` (the mapping that holds its last part) takes; empty if unknown."""
    model = _model_at(schema, data, path)
    return _keys(model) if model is not None else set()


def allowed_values(schema: Any, data: Any, path: tuple[Any, ...]) -> list[Any]:
    """The values key ``path`` may take where its type is a fixed set (a Literal); empty otherwise."""
    model = _model_at(schema, data, path) if path else None
    field = None if model is None else _field(model, path[-1])
    if field is None:
        return []
    return [v for member in _members(field.annotation) if typing.get_origin(member) is typing.Literal for v in typing.get_args(member)]


def _node(data: Any, path: tuple[Any, ...]) -> Any:
    for part in path:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def message(error: dict[str, Any], schema: Any, data: Any, path: tuple[Any, ...]) -> tuple[tuple[Any, ...], str]:
    """The user's key path and pydantic's message for ``error`` found at ``path``: its prefix dropped,
    a key that a validator's message starts with (``joints.j9: …``) joined to the path, a "did you
    mean" for an unknown key (the keys of the model there) or a value outside a fixed set, and a
    missing key's values where it takes one of a fixed set."""
    text = error["msg"]
    for prefix in ("Value error, ", "Assertion failed, "):
        text = text.removeprefix(prefix)
    named = re.match(r"([A-Za-z_]\w*(?:\.[\w*]+)*): (.*)", text, re.S)
    node = _node(data, path)
    if named and isinstance(node, dict) and named.group(1).split(".")[0] in node:
        path, text = path + tuple(named.group(1).split(".")), named.group(2)
    if error["type"] == "extra_forbidden" and path:
        text = f"unknown key{did_you_mean(str(path[-1]), allowed_keys(schema, data, path))}"
    elif error["type"] == "missing" and (values := allowed_values(schema, data, path)):
        text += f" (one of {', '.join(repr(v) for v in values)})"
    elif error["type"] in ("literal_error", "union_tag_invalid"):
        ctx = error.get("ctx", {})
        given = ctx.get("tag", error.get("input"))
        expected = re.findall(r"'([^']*)'", str(ctx.get("expected", ctx.get("expected_tags", ""))))
        text += did_you_mean(given, expected) if isinstance(given, str) else ""
    return path, text
