"""A sweep's points: the Cartesian product of its axes applied to the base experiment, each a
validated :class:`ExperimentConfig` identified by a hash of its resolved config."""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import json
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from mrrsim.config import ConfigError, ExperimentConfig, read_experiment, validate
from mrrsim.config.robot import inline_standard_robots
from mrrsim.config.overrides import set_key
from mrrsim.config.sweep import Axis, SweepConfig


@dataclasses.dataclass(frozen=True)
class Point:
    """One experiment of a sweep: its axis values (by axis name), config and identity."""

    values: dict[str, Any]
    """Its axis values, by axis name."""
    config: ExperimentConfig
    """Its validated experiment config."""
    key: str
    """The first 16 hex digits of the SHA-256 of the resolved config's canonical JSON."""


def axis_values(axis: Axis, seed: int, position: int) -> list[Any]:
    """The values of one axis; random draws come from a generator seeded by (seed, position)."""
    if axis.values is not None:
        return list(axis.values)
    if axis.linspace is not None:
        s = axis.linspace
        return [float(v) for v in np.linspace(s.start, s.stop, s.num)]
    r = axis.random
    rng = np.random.default_rng([seed, position])
    if r.integer:
        return [int(v) for v in rng.integers(int(r.low), int(r.high), r.draws, endpoint=True)]
    if r.log:
        return [float(v) for v in np.exp(rng.uniform(np.log(r.low), np.log(r.high), r.draws))]
    return [float(v) for v in rng.uniform(r.low, r.high, r.draws)]


def config_key(config: ExperimentConfig) -> str:
    """The point's identity: its config's hash, plugins aside (where they lie is not what is run)."""
    text = json.dumps(
        config.model_dump(mode="json", by_alias=True, exclude={"plugins"}), sort_keys=True, separators=(",", ":")
    )
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def resolved_base(path: Path, assignments: dict[str, Any], plugins: Sequence[str] = ()) -> dict[str, Any]:
    """The base experiment at ``path`` as a plain document with ``assignments`` (dotted keys) set,
    the job's ``plugins`` joined to its own (so that every point carries them to its worker), its
    robot files read in and its standard robots written out inline (named as before), so that
    later keys can reach their plant parameters and the hash covers them."""
    data = read_experiment(path, plugins)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the base experiment must be a mapping")
    for key, value in assignments.items():
        set_key(data, key, value, "set: ")
    return inline_standard_robots(data)


def points(sweep: SweepConfig, directory: Path) -> list[Point]:
    """Every point of ``sweep`` (whose file lies in ``directory``), validated, in axis order
    (the last axis varying fastest). Two points with the same resolved config are an error.

    Parameters
    ----------
    sweep
        The sweep.
    directory
        The directory its file lies in.
    """
    base = resolved_base((directory / sweep.base).resolve(), sweep.set, sweep.plugins)
    values = [axis_values(a, sweep.seed, i) for i, a in enumerate(sweep.axes)]
    out, seen = [], {}
    for combination in itertools.product(*values):
        data = copy.deepcopy(base)
        for axis, value in zip(sweep.axes, combination):
            set_key(data, axis.key, value, f"axis {axis.name}: ")
        shown = ", ".join(f"{a.name}={v}" for a, v in zip(sweep.axes, combination))
        config = validate(data, ExperimentConfig, f"{sweep.name} point ({shown})")
        key = config_key(config)
        if key in seen:
            raise ConfigError(f"{sweep.name}: points ({seen[key]}) and ({shown}) are the same experiment")
        seen[key] = shown
        out.append(Point({a.name: v for a, v in zip(sweep.axes, combination)}, config, key))
    return out
