"""The house's imports as a graph, read from the source (ast), for the contract tests: every import
at module level or inside a function, absolute, relative (``from . import x``) or through a
package's face (``from mrrsim import fuzzy``), resolved to the module it loads.

An import of one's own ancestor package is left out of the graph: Python has imported it before
the module itself, so it cannot close a circle.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Import:
    """One import: the importing module, the module it loads, the names it takes, and its line."""

    source: str
    target: str
    names: tuple[str, ...]
    line: int


def modules(package: Path) -> dict[str, Path]:
    """Every module under ``package`` (a folder with ``__init__.py``) by dotted name."""
    found = {}
    for path in package.rglob("*.py"):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


def _resolve(name: str, known: dict[str, Path]) -> str | None:
    """The longest known module that ``name`` (a module, or a module's attribute) starts with."""
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def imports(package: Path) -> list[Import]:
    """Every import in the package that loads one of its own modules."""
    known = modules(package)
    root = package.name
    found = []
    for source, path in known.items():
        here = source.split(".") if path.name == "__init__.py" else source.split(".")[:-1]
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [(a.name, ()) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join(here[: len(here) - node.level + 1] + ([node.module] if node.module else []))
                # `from P import x`: x is a submodule (it loads P.x) or a name of P
                targets = [(f"{base}.{a.name}", (a.name,)) for a in node.names]
            else:
                continue
            for name, taken in targets:
                if name.split(".")[0] != root:
                    continue
                target = _resolve(name, known)
                if target is not None:
                    found.append(Import(source, target, taken if target != name else (), node.lineno))
    return found


def circles(edges: list[Import]) -> list[list[str]]:
    """The import circles: each set of modules that import one another round (Tarjan's strongly
    connected components of more than one module)."""
    graph: dict[str, set[str]] = {}
    for edge in edges:
        graph.setdefault(edge.target, set())
        if edge.target != edge.source and not edge.source.startswith(edge.target + "."):
            graph.setdefault(edge.source, set()).add(edge.target)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def private_imports(edges: list[Import]) -> list[str]:
    """Each import of another module's ``_private`` name: ``source:line imports target._name``."""
    return [
        f"{e.source}:{e.line} imports {e.target}.{name}"
        for e in edges
        for name in e.names
        if name.startswith("_") and not name.startswith("__") and e.target != e.source
    ]
