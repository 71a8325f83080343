"""The plant a calibration ships: the accepted plant nearest the centre of its set, as robot files
and an experiment on them (:func:`write_centre`, written by every ``mrrsim calibrate``), and the
same plant rebuilt from the study's committed outputs and rounded, as the shipped files
(:func:`rebuild`, run by ``scripts/rebuild_thesis_plant.py``).

A centre robot file is the standard robot's file with the plant's joint keys, under the standard
robot's label (``parallel`` stays ``parallel``), so that a suite on it reads, records and lays out
as the standard robot does.
"""

from __future__ import annotations

import csv
import math
import re
import textwrap
from pathlib import Path
from typing import Any

import yaml

from mrrsim.config import ConfigError, read_yaml
from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.config.kinds import load_config
from mrrsim.config.overrides import set_key
from mrrsim.config.robot import is_path
from mrrsim.resources import configs_dir
from mrrsim.tune.plants import Plant, plant_id, spread

#: Significant digits of the shipped plant's numbers (issue 52: at most four).
DIGITS = 4


def _where(config: CalibrateConfig, plant: Plant, digits: int | None = None) -> str:
    ratios = ", ".join(f"{k} {v:.3f}" for k, v in (plant.ratios or {}).items())
    rounded = "" if digits is None else f", rounded to {digits} significant digits"
    return (
        f"{config.name}: the accepted plant nearest the centre of the set (variant {plant.variant}, {plant.phase} "
        f"trial {plant.number}){rounded}; PD MSE / target{' before rounding' if rounded else ''}: {ratios}"
    )


def _joints(world: dict[str, Any]) -> dict[str, dict[str, Any]]:
    joints: dict[str, dict[str, Any]] = {}
    for key, value in world.items():
        parts = key.split(".")
        if parts[:3] == ["robots", "*", "joints"] and len(parts) == 5:
            joints.setdefault(parts[3], {})[parts[4]] = value
    return joints


def robot_text(robot: str, world: dict[str, Any], where: str) -> str:
    """The standard ``robot``'s file under its own label, with the plant's joint keys of ``world``."""
    text = re.sub(r"^name: .*$", f"name: {robot}", (configs_dir() / "robots" / f"{robot}.yaml").read_text(), 1, re.M)
    joints = _joints(world)
    body = yaml.safe_dump({"joints": joints}, sort_keys=False) if joints else ""
    header = textwrap.wrap(f"The {robot} robot with the plant of {where}.", 98, break_on_hyphens=False)
    return "".join(f"# {line}\n" for line in header) + text + body


def _experiment_source(config: CalibrateConfig, config_dir: Path) -> Path:
    return (config_dir / (config.protocol.experiment if config.protocol else config.base)).resolve()


def _standard_robots(source: Path, document: dict[str, Any]) -> list[str]:
    robots = document.get("robots", [])
    for robot in robots:
        if not isinstance(robot, str) or is_path(robot):
            raise ConfigError(f"{source}: robots: the centre's robot files are written for standard robots, got {robot!r}")
    return robots


def write_centre(
    config: CalibrateConfig, config_dir: Path, plant: Plant, tuned: dict[str, float] | None, directory: Path
) -> list[Path]:
    """The plant nearest the centre as files to ship: ``robots/<name>_<robot>.yaml`` per robot of
    the experiment (:func:`robot_text`), and ``paper_<name>.yaml``, the protocol's experiment
    (else the calibration's base) on those robots with the plant's loop keys, its gains and the
    protocol's ``tuned`` values."""
    source = _experiment_source(config, config_dir)
    document = read_yaml(source)
    (directory / "robots").mkdir(parents=True, exist_ok=True)
    where = _where(config, plant)
    files, names = [], []
    for robot in _standard_robots(source, document):
        path = directory / "robots" / f"{config.name}_{robot}.yaml"
        path.write_text(robot_text(robot, plant.world, where))
        files.append(path)
        names.append(f"robots/{path.name}")  # relative to the experiment, here and once shipped in configs/
    for key, value in {**_loop_keys(plant), **(tuned or {})}.items():  # tuned: the protocol's, mapped by its space
        set_key(document, key, value)
    document.update(name=f"paper_{config.name}", robots=names)
    path = directory / f"paper_{config.name}.yaml"
    header = f"# {source.name} on {where}" + (f"; {', '.join(sorted(tuned))} tuned by the protocol" if tuned else "") + "\n"
    path.write_text(header + yaml.safe_dump(document, sort_keys=False, allow_unicode=True))
    return [path, *files]


def _loop_keys(plant: Plant) -> dict[str, Any]:
    """The plant's experiment keys outside its robots, and its gains in the shared tuning block."""
    keys = {k: v for k, v in plant.world.items() if k.split(".")[0] != "robots"}
    return {**keys, **{f"tuning.{k}": v for k, v in plant.gains.items()}}


# --- the shipped plant, rebuilt from the committed outputs ---------------------------------------


def significant(value: Any, digits: int = DIGITS) -> Any:
    """``value`` rounded to ``digits`` significant digits (an int, such as a delay in ticks, as it is)."""
    if isinstance(value, bool) or not isinstance(value, float) or value == 0 or not math.isfinite(value):
        return value
    return float(f"{value:.{digits}g}")


def _cell(text: str) -> Any:
    try:
        return int(text)
    except ValueError:
        return float(text)


def read_plants(path: Path) -> list[Plant]:
    """The plants of a calibration's ``plants.csv`` (or its accepted rows, ``accepted_plants.csv``), read
    as :func:`mrrsim.tune.calibrate._write_plants` writes them: every column not named below is an
    experiment key of the plant."""
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    plants = []
    fixed = {"variant", "phase", "trial", "accepted"}
    for row in rows:
        world = {
            k: _cell(v)
            for k, v in row.items()
            if k not in fixed and not k.startswith(("tuning.", "ratio ")) and v != ""
        }
        gains = {k.split(".", 1)[1]: _cell(v) for k, v in row.items() if k.startswith("tuning.") and v != ""}
        ratios = {k.split(" ", 1)[1]: float(v) for k, v in row.items() if k.startswith("ratio ") and v != ""}
        plants.append(
            Plant(row["variant"], row["phase"], int(row["trial"]), {}, world, gains, ratios or None, row["accepted"] == "True")
        )
    return plants


def read_tuned(path: Path, plant: Plant) -> dict[str, float]:
    """The protocol's tuned keys for ``plant``, from its ``results.csv`` (``tuned``: key=value;…)."""
    with path.open(newline="") as f:
        for row in csv.DictReader(f):
            if row["plant"] == plant_id(plant):
                return {k: float(v) for k, v in (item.split("=", 1) for item in row["tuned"].split(";"))}
    raise ConfigError(f"{path}: no protocol row for the centre {plant_id(plant)}")


def set_scalars(text: str, values: dict[str, Any], what: str) -> str:
    """``text``, a YAML document whose keys ``section.key`` are block mappings two deep, with those
    keys' values replaced in place (its comments and layout kept)."""
    lines, section, found = text.splitlines(keepends=True), None, set()
    for i, line in enumerate(lines):
        top = re.match(r"^([A-Za-z_]\w*):", line)
        if top:
            section = top.group(1)
            continue
        inner = re.match(r"^(  )([A-Za-z_]\w*)(: *)([^#\n]*?)( *#.*)?$", line.rstrip("\n"))
        if inner and f"{section}.{inner.group(2)}" in values:
            key = f"{section}.{inner.group(2)}"
            lines[i] = f"{inner.group(1)}{inner.group(2)}{inner.group(3)}{values[key]!r}{inner.group(5) or ''}\n"
            found.add(key)
    if missing := sorted(set(values) - found):
        raise ConfigError(f"{what}: no block key {', '.join(missing)} to set")
    return "".join(lines)


def rebuild(calibrate: Path, study: Path, experiment: Path, digits: int = DIGITS) -> dict[Path, str]:
    """The shipped centre from the study's committed outputs: path → text of each robot file
    (``robots/<name>_<robot>.yaml`` beside ``experiment``) and of ``experiment`` with the centre's loop keys,
    gains and protocol-tuned keys, every number rounded to ``digits`` significant digits.

    ``study`` holds ``accepted_plants.csv`` (the run's accepted plants, in its order) and
    ``protocol_results.csv``; the centre is found again from the accepted plants, as the run did
    (:func:`mrrsim.tune.plants.spread`)."""
    config = load_config("calibrate", calibrate)
    centre, _ = spread(read_plants(study / "accepted_plants.csv"), 1)
    if centre is None:
        raise ConfigError(f"{study / 'accepted_plants.csv'}: no accepted plant")
    tuned = read_tuned(study / "protocol_results.csv", centre)
    world = {k: significant(v, digits) for k, v in centre.world.items()}
    where = _where(config, centre, digits)
    source = _experiment_source(config, calibrate.parent)
    out: dict[Path, str] = {}
    for robot in _standard_robots(source, read_yaml(source)):
        out[experiment.parent / "robots" / f"{config.name}_{robot}.yaml"] = robot_text(robot, world, where)
    keys = {k: significant(v, digits) for k, v in {**_loop_keys(centre), **tuned}.items()}
    out[experiment] = set_scalars(experiment.read_text(), keys, str(experiment))
    return out
