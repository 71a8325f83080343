"""Every kind of config a command reads, as one registry: :data:`CONFIG_KINDS`.

A kind is one :class:`ConfigKind` entry: the keys only it has (how a document is told to be of
it), its schema, how it is loaded with ``--set`` overrides and ``--plugin`` names
(:func:`load_config`, which every ``load_*`` function wraps), what ``mrrsim validate`` checks, its
driver, and, for a job that saves its config beside its outputs, the file and the default folder
(:func:`mrrsim.sweep.job.start_job`).

The schema, check and driver of a kind live in the layer that owns it, often above this one (a
tuning study's in :mod:`mrrsim.tune`). So an entry names them as ``"module:attribute"`` and they
are imported when first used: the config layer imports nothing above it, and ``mrrsim --help``
imports no layer to list the kinds. A plugin's kind may give the objects themselves.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mrrsim.registry import Registry

#: An object, or where it is: ``"module:attribute"``.
Ref = str | Callable[..., Any] | type


def resolve(ref: Ref) -> Any:
    """The object ``ref`` names (an object is itself)."""
    if not isinstance(ref, str):
        return ref
    module, _, attribute = ref.partition(":")
    return getattr(importlib.import_module(module), attribute)


@dataclasses.dataclass(frozen=True)
class ConfigKind:
    """A kind of config.

    Parameters
    ----------
    title
        What a document of the kind is, in messages (``"a sweep"``).
    marks
        Keys only this kind has, any of which tells a document to be of it.
    priority
        When its marks are tried: lower first (a kind whose document also has another kind's mark,
        as a calibration has a tuning study's ``budget:``, goes before it).
    schema
        The pydantic model it validates with, or ``schema(data, source)`` giving it.
    check
        ``check(path, overrides, plugins) -> (summary, warnings)``: what ``mrrsim validate`` builds
        before it says valid (every run, point or start, so that errors pydantic cannot see show).
    driver
        What runs a config of the kind (``run_sweep``, ``run_tune``, …).
    read
        ``read(path, overrides, plugins) -> (data, source)``: the document with its plugins loaded
        and its files read in (default :func:`mrrsim.config.read_with_overrides`).
    prepare
        ``prepare(data, schema, **options)``: the document cut or completed before validation
        (``--robots``, ``--controllers``), returning it.
    saved
        The file a job saves its config as in its output directory (``"sweep.yaml"``), if any.
    folder
        A job's default output directory under ``logs/`` (``"sweeps"``), if any.
    """

    title: str
    marks: tuple[str, ...]
    priority: int
    schema: Ref
    check: Ref
    driver: Ref
    read: Ref = "mrrsim.config:read_with_overrides"
    prepare: Ref | None = None
    saved: str | None = None
    folder: str | None = None


def _check_kind(name: str, kind: ConfigKind) -> None:
    taken = {m: other for other, k in CONFIG_KINDS.items() if other != name for m in k.marks}
    shared = sorted(set(kind.marks) & taken.keys())
    if shared:
        raise ValueError(f"config kind {name!r}: its marks {shared} are another kind's; give it keys of its own")


CONFIG_KINDS: Registry[ConfigKind] = Registry("config kind", _check_kind)
"""Every config kind by name, in the order ``mrrsim validate --kind`` lists them."""


def register_kind(name: str, kind: ConfigKind) -> ConfigKind:
    """Register a config kind as ``name``; its marks must be its own.

    Parameters
    ----------
    name
        The kind's name (``--kind NAME``).
    kind
        The kind.
    """
    return CONFIG_KINDS.register(name, kind)


def config_kind(data: Any) -> str | None:
    """The kind of the config document ``data``, or None if its keys do not say: the first kind,
    by priority, that has one of its marks in the document.

    Parameters
    ----------
    data
        A config document (its top level).
    """
    if isinstance(data, dict):
        for name, kind in sorted(CONFIG_KINDS.items(), key=lambda item: item[1].priority):
            if any(mark in data for mark in kind.marks):
                return name
    return None


def undetected(source: str) -> str:
    """The message for a document whose keys name no kind: every kind's marks."""
    told = ", ".join(f"{k.title} {' or '.join(f'{m}:' for m in k.marks)}" for k in CONFIG_KINDS.values())
    return (
        f"{source}: cannot tell which kind of config this is from its keys ({told}; a robot is checked by "
        f"mrrsim model); pass --kind"
    )


def load_config(name: str, path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = (), **options):
    """The config of kind ``name`` at ``path``, with ``--set`` overrides and ``--plugin`` names,
    prepared with ``options`` and validated.

    Parameters
    ----------
    name
        The kind (:data:`CONFIG_KINDS`).
    path
        The config file.
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    **options
        The kind's own (``robots``, ``controllers``).
    """
    from mrrsim.config.loading import validate

    kind = CONFIG_KINDS.resolve(name)
    data, source = resolve(kind.read)(path, overrides, plugins)
    schema = resolve(kind.schema)
    if not isinstance(schema, type):
        schema = schema(data, source)
    if kind.prepare is not None:
        data = resolve(kind.prepare)(data, schema, **options)
    return validate(data, schema, source)


_HERE = "mrrsim.config"
for _name, _kind in {
    "experiment": ConfigKind(
        "an experiment", ("robots", "controllers"), 50, f"{_HERE}.experiment:ExperimentConfig",
        "mrrsim.experiment.suite:check_experiment", "mrrsim.experiment:run", prepare=f"{_HERE}:subsets",
    ),
    "sweep": ConfigKind(
        "a sweep", ("axes",), 10, f"{_HERE}.sweep:SweepConfig", "mrrsim.sweep.run:check_sweep",
        "mrrsim.sweep.run:run_sweep", saved="sweep.yaml", folder="sweeps",
    ),
    "tune": ConfigKind(
        "a tuning study", ("budget", "held_out"), 30, f"{_HERE}.tune:TuneConfig", "mrrsim.tune.run:check_tune",
        "mrrsim.tune.run:run_tune", prepare=f"{_HERE}.tune:tuned_subset", saved="tune.yaml", folder="tune",
    ),
    "calibrate": ConfigKind(
        "a calibration", ("tolerance", "protocol", "sample"), 20, f"{_HERE}.calibrate:CalibrateConfig",
        "mrrsim.tune.calibrate:check_calibrate", "mrrsim.tune.calibrate:run_calibrate", saved="calibrate.yaml",
        folder="calibrate",
    ),
    "stability": ConfigKind(
        "a stability case", ("kind",), 70, "mrrsim.stability.cases:case_schema", "mrrsim.stability.cases:check_case",
        "mrrsim.stability.cases:run_case", prepare="mrrsim.stability.cases:known_keys",
    ),
    "robustness": ConfigKind(
        "a robustness example", ("function", "plant"), 60, f"{_HERE}.robustness:example_schema",
        "mrrsim.robustness.examples:check_example", "mrrsim.robustness.examples:analyse_example",
    ),
    "identify": ConfigKind(
        "an identification", ("recordings",), 40, f"{_HERE}.identify:IdentifyConfig",
        "mrrsim.identify.run:check_identify", "mrrsim.identify.run:identify", read=f"{_HERE}.identify:read_identify",
    ),
}.items():  # fmt: skip
    register_kind(_name, _kind)

KINDS = tuple(CONFIG_KINDS)
"""The names of mrrsim's own kinds (a plugin's are in :data:`CONFIG_KINDS` too)."""
