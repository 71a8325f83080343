"""Plugins: a user's modules that add entries to mrrsim's registries (controller types, recording
sinks, inference engines, robot modules, stability cases), loaded without Python glue.

A plugin is a module, or a Python file, whose top level calls each registry's own registration
(``register_controller``, ``register_sink``, ``ENGINES.register``, ``MODULES.register``,
``CASES.register``): the same call mrrsim's own entries make. No schema copies a registry when it
is imported, so a plugin loaded at any time before a config is validated is seen by it. Three ways
in:

- an installed package's entry point in the ``mrrsim.plugins`` group (a module, or a callable,
  which is called), loaded once per process before the first config is validated; one that fails
  to load only warns (:class:`PluginWarning`), since it is not the config's;
- a config's ``plugins:`` list (:mod:`mrrsim.config.plugins` resolves its files);
- ``--plugin MODULE`` on the command line, which joins the config's list.

A name with a ``/`` or a ``.py`` suffix is a file, imported as a module named by its stem (so that
a Dask worker that loads the same file makes the same module); anything else is imported by name.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import sys
import warnings
from pathlib import Path
from types import ModuleType

from mrrsim.registry import PLUGINS

GROUP = "mrrsim.plugins"
"""The entry-point group installed packages declare their plugins in."""

_entry_points_loaded = False


class PluginError(ImportError):
    """A plugin named by a config or ``--plugin`` that cannot be imported; the message names it."""


class PluginWarning(UserWarning):
    """An installed entry point that failed to load (and was skipped)."""


def is_file(name: str) -> bool:
    """Whether a plugin's name is a file (a ``/`` or a ``.py`` suffix) rather than a module name."""
    return "/" in name or name.endswith(".py")


def _import_file(path: Path) -> ModuleType:
    if not path.is_file():
        raise PluginError("no such file")
    name = path.stem
    loaded = sys.modules.get(name)
    if loaded is not None:
        if getattr(loaded, "__file__", None) and Path(loaded.__file__).resolve() == path.resolve():
            return loaded
        raise PluginError(
            f"a module named {name!r} is imported already (from {getattr(loaded, '__file__', '?')}); rename the file"
        )
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def load_plugin(name: str) -> ModuleType:
    """Import the plugin ``name`` (a module name, or an absolute path to a ``.py`` file) once; a
    :class:`PluginError` names it and the import's error."""
    try:
        if is_file(name):
            path = Path(name)
            if not path.is_absolute():
                raise PluginError("a plugin file must be given as an absolute path here")
            module = _import_file(path)
        else:
            module = importlib.import_module(name)
    except PluginError as err:
        raise PluginError(f"plugin {name!r} cannot be imported: {err}") from None
    except ModuleNotFoundError as err:
        hint = ""
        if err.name == name and Path(f"{name}.py").is_file():  # a file in the working directory, named as a module
            hint = f"; {name}.py is a file here: give it as --plugin {name}.py (or plugins: [{name}.py])"
        raise PluginError(f"plugin {name!r} cannot be imported: {_one_line(err)}{hint}") from err
    except Exception as err:  # the plugin's own code failed: say what, in one line
        raise PluginError(f"plugin {name!r} cannot be imported: {_one_line(err)}") from err
    if name not in PLUGINS:
        PLUGINS.append(name)
    return module


def _one_line(err: Exception) -> str:
    return f"{type(err).__name__}: {' '.join(str(err).split())}"


def load_entry_points() -> None:
    """Load every installed ``mrrsim.plugins`` entry point, once per process; one that fails warns
    and is skipped."""
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    for point in importlib.metadata.entry_points(group=GROUP):
        label = f"{point.name} ({point.value})"
        try:
            target = point.load()
            if callable(target) and not isinstance(target, ModuleType):
                target()
        except Exception as err:
            warnings.warn(
                f"mrrsim: plugin entry point {label} failed to load and is skipped: {_one_line(err)}",
                PluginWarning,
                stacklevel=2,
            )
            continue
        PLUGINS.append(label)
