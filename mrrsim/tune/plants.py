"""The plants a calibration evaluates (:class:`Plant`), what it maps per variant
(:class:`VariantMap`), the acceptance rule, and a plant as an experiment: the types that
calibration, its report and its protocol share."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

import numpy as np

from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.config.tune import Condition, Parameter
from mrrsim.tune.score import record_failure, target_distances
from mrrsim.tune.space import experiment_document


@dataclasses.dataclass(frozen=True)
class Plant:
    """One evaluated candidate: its variant, parameters, experiment keys and gains, and its ratios."""

    variant: str
    phase: str
    number: int
    params: dict[str, float]
    world: dict[str, Any]
    gains: dict[str, Any]
    """The baseline's own tuning keys the candidate sets (its Kp, Kd), as the entry holds them."""
    ratios: dict[str, float] | None
    """Per target label, ours / target (its geometric mean over the training runs); None if a run failed."""
    accepted: bool


@dataclasses.dataclass
class VariantMap:
    """What the map phase found for one variant."""

    variant: str
    boxes: list[list[Parameter]]
    touches_bound: list[str]
    """Sides of the space's own bounds that accepted plants touch (widen them and rerun)."""
    still_touching: list[str]
    """Sides of the last box that accepted plants still touch after the last round."""
    regions: int


def plant_id(plant: Plant) -> str:
    """The plant's name in file names and the protocol's ``results.csv``: variant-phase-trial, each
    run of other characters one ``-``."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", f"{plant.variant}-{plant.phase}-{plant.number}")


def accepted(ratios: dict[str, float] | None, tolerance: float) -> bool:
    """Every target met within ± ``tolerance``, relative."""
    return ratios is not None and all(1.0 - tolerance <= r <= 1.0 + tolerance for r in ratios.values())


def ratios_of(records: list[dict[str, Any] | None], config: CalibrateConfig) -> dict[str, float] | None:
    """Per target, the geometric mean over the training runs of ours / target; None if any run failed."""
    if any(record_failure(r) is not None for r in records):
        return None
    logs = np.mean([target_distances(r, config.objective, signed=True) for r in records], axis=0)
    return {t.label: float(v) for t, v in zip(config.objective.targets, np.exp(logs))}


def plant_document(plant: Plant, base: dict[str, Any]) -> dict[str, Any]:
    """The experiment ``base`` with the plant's experiment keys and its gains in the shared tuning
    block (Sec. 4.4.1: every controller runs with the same Kp, Kd)."""
    seed, baseline = base.get("seed", 0), base.get("baseline", "PD")
    document = experiment_document(base, Condition(name="plant"), seed, base["controllers"], baseline, plant.world)
    document["tuning"] = {**document.get("tuning", {}), **plant.gains}
    return document


def features(plant: Plant, keys: list[str]) -> list[float]:
    """A plant's coordinates shared by every variant: its experiment keys and gains, in log (all positive
    but a delay), by ``keys``."""
    values = {**plant.world, **{f"tuning.{k}": v for k, v in plant.gains.items()}}
    out = []
    for key in keys:
        value = values[key]
        value = float(np.mean(value)) if isinstance(value, list) else float(value)
        out.append(math.log(value) if value > 0 and "delay" not in key else value)
    return out


def spread(plants: list[Plant], count: int) -> tuple[Plant | None, list[Plant]]:
    """(the plant nearest the centre of ``plants``, ``count`` of them chosen by farthest-point sampling
    from it) in the plants' shared coordinates, each scaled to [0, 1] over the set."""
    if not plants:
        return None, []
    keys = sorted(set.intersection(*(set(plant.world) | {f"tuning.{k}" for k in plant.gains} for plant in plants)))
    x = np.asarray([features(p, keys) for p in plants], dtype=float)
    span = np.ptp(x, axis=0)
    x = (x - x.min(axis=0)) / np.where(span > 0, span, 1.0)
    centre = int(np.argmin(((x - x.mean(axis=0)) ** 2).sum(axis=1)))
    chosen = [centre]
    distance = ((x - x[centre]) ** 2).sum(axis=1)
    while len(chosen) < min(count, len(plants)):
        nxt = int(np.argmax(distance))
        chosen.append(nxt)
        distance = np.minimum(distance, ((x - x[nxt]) ** 2).sum(axis=1))
    return plants[centre], [plants[i] for i in chosen]
