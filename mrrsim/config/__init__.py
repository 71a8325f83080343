"""Config files: pydantic schemas loaded from YAML, with errors that name the file and key."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.config.kinds import load_config
from mrrsim.config.loading import ConfigError, load, read_yaml, validate
from mrrsim.config.overrides import apply_override, select
from mrrsim.config.plugins import Pluggable, read_plugins
from mrrsim.config.robot import inline_standard_robots, load_robot, read_robot_files, standard_robot
from mrrsim.config.rules_files import read_rules_files

__all__ = [
    "ConfigError",
    "ExperimentConfig",
    "Pluggable",
    "apply_override",
    "load",
    "load_experiment",
    "load_robot",
    "read_experiment",
    "read_robot_files",
    "read_with_overrides",
    "read_yaml",
    "standard_robot",
    "validate",
]


def read_experiment(path: str | Path, plugins: Sequence[str] = ()) -> Any:
    """The config document at ``path``, its plugins (and the ``--plugin`` names ``plugins``) loaded
    (:func:`read_plugins`), its robot files and controllers' rule files read in
    (:func:`read_robot_files`, :func:`read_rules_files`). A document with ``extends: other.yaml`` (a
    path relative to it) is that experiment read the same way, each top-level key the document
    gives replacing the other's whole: so the baselines suite runs the main job's plant, loop and
    tuning without a copy of their numbers.

    Parameters
    ----------
    path
        A config file (YAML).
    plugins
        ``--plugin`` names loaded besides the config's own.
    """
    return _read(Path(path), plugins, ())


def _read(path: Path, plugins: Sequence[str], seen: tuple[Path, ...]) -> Any:
    """:func:`read_experiment` of ``path``, which the files ``seen`` extend (a circle is an error)."""
    directory = path.resolve().parent
    data = read_yaml(path)
    extends = data.pop("extends", None) if isinstance(data, dict) else None
    data = read_robot_files(read_plugins(data, directory, str(path), plugins), directory, str(path))
    data = read_rules_files(data, directory, str(path))
    if extends is None:
        return data
    base = (directory / str(extends)).resolve()
    if base in (*seen, path.resolve()):
        raise ConfigError(f"{path}: extends: {extends} extends this file again")
    return {**_read(base, plugins, (*seen, path.resolve())), **data}


def read_with_overrides(
    path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()
) -> tuple[Any, str]:
    """The config document at ``path`` (:func:`read_experiment`) with ``--set`` overrides applied,
    and how to name it in errors. A robot path that an override gives
    (``--set 'robots=[my_arm.urdf]'``) is relative to the working directory, where it was typed.

    Parameters
    ----------
    path
        A config file (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    """
    data = read_experiment(path, plugins)
    robots = [a for a in overrides if a.startswith("robots")]
    if any(a.startswith("robots.") for a in robots):  # a key into a standard robot: write it out
        inline_standard_robots(data)
    for assignment in overrides:
        data = apply_override(data, assignment)
    source = str(path) + (" (with --set " + ", ".join(overrides) + ")" if overrides else "")
    if robots:
        read_robot_files(data, Path.cwd(), source)
    if any(a.startswith("controllers") for a in overrides):  # a rules_file given by --set is relative to the cwd
        read_rules_files(data, Path.cwd(), source)
    return data, source


def load_experiment(
    path: str | Path,
    overrides: Sequence[str] = (),
    plugins: Sequence[str] = (),
    robots: Sequence[str] = (),
    controllers: Sequence[str] = (),
) -> ExperimentConfig:
    """The experiment config at ``path`` with ``--set`` overrides and ``--plugin`` names, cut to the
    ``robots`` and ``controllers`` named (by label; the baseline is always kept, as PIm needs it),
    validated as one document.

    Parameters
    ----------
    path
        An experiment config (YAML).
    overrides
        ``--set`` assignments, ``key=value``, applied in turn.
    plugins
        ``--plugin`` names: modules or ``.py`` files loaded first.
    robots
        Robot labels to keep; empty: all.
    controllers
        Controller names or labels to keep; empty: all.
    """
    return load_config("experiment", path, overrides, plugins, robots=robots, controllers=controllers)


def subsets(data: Any, schema: type, robots: Sequence[str] = (), controllers: Sequence[str] = ()) -> Any:
    """An experiment document cut to the ``robots`` and ``controllers`` named (the baseline kept):
    the experiment kind's ``prepare``.

    Parameters
    ----------
    data
        The document.
    schema
        Its schema (:class:`ExperimentConfig`), whose baseline default a document without one keeps.
    robots
        Robot labels to keep; empty: all.
    controllers
        Controller names or labels to keep; empty: all.
    """
    if robots:
        select(data, "robots", robots, "--robots")
    if controllers:
        baseline = data.get("baseline", schema.model_fields["baseline"].default)
        select(data, "controllers", [*controllers, baseline], "--controllers")
    return data
