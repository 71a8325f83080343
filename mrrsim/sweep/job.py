"""The prologue every resumable job shares (``mrrsim sweep``, ``tune``, ``calibrate``): the config
loaded, its output directory chosen, a resume's saved plugins loaded, everything the job will run
built (so that a bad key fails before anything is written), the directory checked, and the config
saved beside the outputs under its kind's name (:data:`mrrsim.config.kinds.CONFIG_KINDS`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Generic, TypeVar

import yaml

from mrrsim.config.kinds import CONFIG_KINDS, load_config
from mrrsim.config.plugins import resumed
from mrrsim.record.files import check_output

P = TypeVar("P")


@dataclasses.dataclass(frozen=True)
class Started(Generic[P]):
    """A started job: its config (with a resume's plugins), its output directory, and what
    ``prepare`` built from the config."""

    config: Any
    """The job's validated config."""
    directory: Path
    """Its output directory, checked and holding the saved config."""
    prepared: P
    """What ``prepare`` returned."""
    opened: Any = None
    """What ``before_save`` returned."""


def start_job(
    kind: str,
    path: str | Path,
    overrides: Sequence[str],
    plugins: Sequence[str],
    out: Path | None,
    prepare: Callable[[Any], P],
    before_save: Callable[[Any, Path, P], Any] | None = None,
    **options,
) -> Started[P]:
    """Start a job of config kind ``kind``: load, choose the directory (``out``, or
    ``logs/<kind's folder>/<name>``), load the saved config's plugins on a resume, ``prepare`` (which
    builds every run, point or start), check the directory, ``before_save`` (e.g. open the studies,
    which refuse a resume with another search before the saved config is overwritten), save the
    config as the kind's file.

    Parameters
    ----------
    kind
        The config kind (``"sweep"``, ``"tune"``, ``"calibrate"``).
    path
        The config file.
    overrides
        ``--set`` assignments.
    plugins
        ``--plugin`` names.
    out
        The output directory; None: the kind's default.
    prepare
        ``prepare(config)``: what the job runs, built from the config.
    before_save
        ``before_save(config, directory, prepared)``, after the check and before the save; what it
        returns is the started job's ``opened``.
    **options
        The kind's loading options (``controllers``).
    """
    entry = CONFIG_KINDS.resolve(kind)
    config = load_config(kind, path, overrides, plugins, **options)
    directory = Path(out) if out is not None else Path("logs") / entry.folder / config.name
    config = resumed(config, directory / entry.saved)
    prepared = prepare(config)
    check_output(directory)
    opened = None if before_save is None else before_save(config, directory, prepared)
    (directory / entry.saved).write_text(yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False))
    return Started(config, directory, prepared, opened)
