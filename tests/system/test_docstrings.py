"""Every function and class on the API pages (``docs/api/*.rst``: each layer's ``__all__``) has a
docstring, and every parameter is documented, after python-control's ``docstrings_test.py``.

The convention is NumPy's (``docs/api/index.md``): a ``Parameters`` section names each parameter
(``name``, ``name : type`` or ``a, b``). A dataclass field may instead carry its own docstring (the
string after it, which autodoc shows as the attribute's), and a pydantic field its
``description``, which the pages show as the model's Parameters (``docs/conf.py``). Public methods
and properties defined in mrrsim are held to the same: autodoc leaves out a member without a
docstring, so a missing one would vanish from the page unseen.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import re
from collections.abc import Callable
from functools import cache
from pathlib import Path

import pytest
from pydantic import BaseModel
from sphinx.pycode import ModuleAnalyzer

API = Path(__file__).resolve().parents[2] / "docs" / "api"


def api_modules() -> list[str]:
    """The modules the API pages document, from their automodule directives."""
    modules = []
    for page in sorted(API.glob("*.rst")):
        modules += re.findall(r"^\.\. automodule:: (\S+)", page.read_text(), re.M)
    return modules


def api_objects() -> list[tuple[str, object]]:
    """(qualified name, object) of every function and class the pages show."""
    found = []
    for name in api_modules():
        module = importlib.import_module(name)
        for attr in module.__all__:
            obj = getattr(module, attr)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                found.append((f"{name}.{attr}", obj))
    return found


def documented(doc: str) -> set[str]:
    """The parameter names a NumPy-style docstring's Parameters sections document."""
    names, lines, inside = set(), doc.splitlines(), False
    for i, line in enumerate(lines):
        heading = i + 1 < len(lines) and line.strip() and re.fullmatch(r"-{3,}", lines[i + 1].strip())
        if heading:
            inside = line.strip() in ("Parameters", "Other Parameters")
        elif inside and line and not line[0].isspace() and not re.fullmatch(r"-{3,}", line):
            names |= {n.strip().lstrip("*") for n in line.split(" : ")[0].split(",")}
    return names


def own_doc(obj: object) -> str:
    """The object's docstring, or "" where it has only one generated for it (a dataclass's)."""
    doc = inspect.getdoc(obj) or ""
    if inspect.isclass(obj) and dataclasses.is_dataclass(obj) and doc.startswith(f"{obj.__name__}("):
        return ""
    if inspect.isclass(obj) and doc == inspect.getdoc(obj.__mro__[1]):
        return ""  # inherited, e.g. an exception's "Common base class for all exceptions"
    return doc


@cache
def attribute_docs(module: str) -> dict[tuple[str, str], list[str]]:
    return ModuleAnalyzer.for_module(module).find_attr_docs()


def parameters(fn: Callable) -> list[str]:
    """The parameters a caller passes: all but self/cls; *args/**kwargs by their bare names."""
    try:
        signature = inspect.signature(fn)
    except (TypeError, ValueError):
        return []
    return [p for p in signature.parameters if p not in ("self", "cls")]


def constructor(cls: type) -> list[str]:
    """The parameters of a class's constructor where it defines one (or a dataclass does)."""
    if getattr(cls, "_is_protocol", False) or (issubclass(cls, BaseException) and "__init__" not in vars(cls)):
        return []
    if not any("__init__" in vars(base) for base in cls.__mro__[:-1] if base.__module__.startswith("mrrsim")):
        return []
    return parameters(cls)


def undocumented(name: str, obj: object) -> list[str]:
    """What is missing for ``obj``: its docstring, or each parameter of it without a line."""
    doc = own_doc(obj)
    if not doc:
        return [f"{name}: no docstring"]
    names = documented(doc)
    if inspect.isfunction(obj):
        return [f"{name}({p}): not in Parameters" for p in parameters(obj) if p not in names]
    if issubclass(obj, BaseModel):
        return [f"{name}.{f}: no description" for f, info in obj.model_fields.items() if not info.description]
    fields = attribute_docs(obj.__module__)
    missing = [
        f"{name}({p}): not in Parameters, no field docstring"
        for p in constructor(obj)
        if p not in names and (obj.__qualname__, p) not in fields
    ]
    for attr, member in vars(obj).items():
        if attr.startswith("_"):
            continue
        target = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
        if not inspect.isfunction(target) or not target.__module__.startswith("mrrsim"):
            continue
        member_doc = member.__doc__ if isinstance(member, property) else inspect.getdoc(target)
        if not (member_doc or (obj.__qualname__, attr) in fields):
            missing.append(f"{name}.{attr}: no docstring")
        elif not isinstance(member, property):
            method_names = documented(inspect.getdoc(target))
            missing += [f"{name}.{attr}({p}): not in Parameters" for p in parameters(target) if p not in method_names]
    return missing


def test_the_api_pages_cover_every_layer():
    layers = {p.name for p in (API.parents[1] / "mrrsim").iterdir() if (p / "__init__.py").is_file()}
    shown = {m.split(".")[1] for m in api_modules()}
    assert layers <= shown, f"layers without an API page: {sorted(layers - shown)}"


def test_the_parameters_parser_reads_numpy_sections():
    """The parser's own hand-worked case: names alone, with types, several on a line, *args."""
    doc = "Summary.\n\nParameters\n----------\na, b : float\n    Two.\nc\n    One.\n**kw\n    More.\n\nReturns\n-------\nx\n    Not a parameter."
    assert documented(doc) == {"a", "b", "c", "kw"}


@pytest.mark.parametrize(("name", "obj"), api_objects(), ids=[name for name, _ in api_objects()])
def test_a_public_object_has_a_docstring_and_documents_its_parameters(name, obj):
    assert undocumented(name, obj) == []
