"""A config's ``plugins:``: the modules and Python files loaded before it is validated.

Every config kind takes the key. Its files are relative to the config that names them, and are
made absolute when the config is read, so that the saved config (a run's ``config.yaml``, a sweep's
``sweep.yaml``, a study's ``tune.yaml``), a Dask worker and a resumed job load the same ones.
``--plugin`` entries join the list, their files relative to the working directory.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence, TypeVar

from pydantic import Field, model_validator

from mrrsim.config.loading import ConfigError, read_yaml
from mrrsim.control.schema import Strict
from mrrsim.plugins import PluginError, is_file, load_entry_points, load_plugin

PLUGINS_DESCRIPTION = (
    "plugins loaded before the config is validated: module names, or Python files (a / or a .py suffix; relative "
    "to this config) that register controller types, sinks, engines, robot modules or stability cases"
)


class Pluggable(Strict):
    """A config that names its plugins. Validating it loads them (and the installed entry points)
    first, so that a document validated anywhere, a Dask worker included, sees their entries."""

    plugins: list[str] = Field(default_factory=list, description=PLUGINS_DESCRIPTION)

    @model_validator(mode="before")
    @classmethod
    def _load_plugins(cls, data: Any) -> Any:
        load_entry_points()
        names = data.get("plugins") if isinstance(data, dict) else None
        for name in names if isinstance(names, list) else ():
            if isinstance(name, str):
                try:
                    load_plugin(name)
                except PluginError as err:
                    raise ValueError(str(err)) from None
        return data


def _absolute(name: str, directory: Path) -> str:
    return str((directory / name).resolve()) if is_file(name) else name


def _load_each(entries: Sequence[tuple[str, str]]) -> list[str]:
    """Load each ``(where, name)`` once; the names in order. A plugin that fails to import is one
    :class:`ConfigError` line that starts with its ``where``."""
    load_entry_points()
    names: list[str] = []
    for where, name in entries:
        if name in names:
            continue
        try:
            load_plugin(name)
        except PluginError as err:
            raise ConfigError(f"{where}: {err}") from None
        names.append(name)
    return names


def read_plugins(data: Any, directory: Path, source: str, extra: Sequence[str] = ()) -> Any:
    """``data`` (a config document) with its ``plugins`` files made absolute (relative to
    ``directory``) and the ``--plugin`` names ``extra`` added (relative to the working directory),
    each loaded; in place. A plugin that fails to import is one :class:`ConfigError` line."""
    if not isinstance(data, dict):
        return data
    named = data.get("plugins", [])
    if not isinstance(named, list) or not all(isinstance(n, str) for n in named):
        raise ConfigError(f"{source}: plugins: expected a list of module names or .py files (got {named!r})")
    entries = [(f"{source}: plugins.{i}", _absolute(n, directory)) for i, n in enumerate(named)]
    names = _load_each(entries + [("--plugin", _absolute(n, Path.cwd())) for n in extra])
    if names or "plugins" in data:
        data["plugins"] = names
    return data


def load_flags(names: Sequence[str]) -> list[str]:
    """Load the ``--plugin`` names of a command that reads no config of its own kind (``mrrsim model``)."""
    return _load_each([("--plugin", _absolute(n, Path.cwd())) for n in names])


P = TypeVar("P", bound=Pluggable)


def resumed(config: P, saved: Path) -> P:
    """``config`` with the plugins that its job's saved config at ``saved`` names loaded and added,
    so that a resume needs no ``--plugin`` (none saved: ``config`` itself)."""
    data = read_yaml(saved) if saved.is_file() else None
    named = data.get("plugins") if isinstance(data, dict) else None
    new = [n for n in named if isinstance(n, str) and n not in config.plugins] if isinstance(named, list) else []
    if not new:
        return config
    _load_each([(f"{saved}: plugins", n) for n in new])
    return config.model_copy(update={"plugins": [*config.plugins, *new]})
