"""``mrrsim calibrate``: the set of plants (and gain mappings) whose runs reach printed targets,
and a protocol run on a spread of them.

Three phases, each through the tuning machinery (Optuna studies in one journal, every experiment
a sweep point in one point store, lock-step batches in-process or on Dask), so a second call
resumes where the first stopped:

1. **localise**: every variant (a tuned entry of the baseline with its own space) is a CMA-ES
   study of the target distance, max over the targets of |log(ours / target)|;
2. **map**: per variant with localising trials near the targets, a box around them, sampled by
   scrambled Sobol points (Optuna's QMC sampler); then, round after round, the box around the
   plants accepted so far (their hull, each side out by ``margin`` × its width; while none is,
   around the plants within half the first box's distance), sampled again, while they are fewer
   than ``sample.enough`` or touch a side of the last box that is not a bound of the space. A plant is accepted if every target is met within the tolerance, relative
   (``1 − tolerance ≤ ours / target ≤ 1 + tolerance``); the accepted set's disjoint regions are
   the single-linkage clusters of the plants in the last box's unit coordinates at twice the
   spacing of the samples in it, n^(−1/d);
3. **protocol** (:mod:`mrrsim.tune.protocol`): on ``protocol.plants`` accepted plants chosen by
   farthest-point sampling from the one nearest the centre, the protocol's tuning and comparison.

Outputs (``logs/calibrate/<name>/``): ``study.journal``, ``points/``, ``evaluations.jsonl``,
``calibrate.yaml``, ``plants.csv`` (every plant evaluated, its ratios and whether accepted),
``calibration.md``, ``set_<variant>.png`` (the accepted set, parameter pairs), ``centre/`` (the
accepted plant nearest the centre as robot files and an experiment, to ship), and the protocol's
outputs (``protocol/``).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from optuna.trial import TrialState
from scipy.cluster.hierarchy import fcluster, linkage

from mrrsim.config.kinds import load_config
from mrrsim.sweep.job import start_job
from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.config.tune import Parameter, TunedController
from mrrsim.sweep.run import executor_for
from mrrsim.sweep.store import PointStore
from mrrsim.tune.calibration_report import calibration_report, write_set_figures
from mrrsim.tune.centre import write_centre
from mrrsim.tune.engine import Evaluations, Setup, open_controller_study, open_studies, tune_groups
from mrrsim.tune.plants import Plant, VariantMap, accepted, ratios_of, spread
from mrrsim.tune.protocol import check_protocol, run_protocol
from mrrsim.tune.space import Space
from mrrsim.tune.study import JOURNAL, ControllerStudy

#: A side of the sampled box is touched if an accepted plant lies within this share of its width.
TOUCH = 0.02


def load_calibrate(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> CalibrateConfig:
    """The calibration config at ``path`` with ``--set`` overrides and ``--plugin`` names, validated.

    Parameters
    ----------
    path
        The calibration config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    """
    return load_config("calibrate", path, overrides, plugins)


def _setup(config: CalibrateConfig, directory: Path) -> Setup:
    """Every variant's start on every training run, and the protocol's tuning on its experiment,
    built before anything runs (:func:`~mrrsim.tune.protocol.check_protocol`)."""
    setup = Setup(config, directory)
    check_protocol(config, directory)
    return setup


def check_calibrate(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check: every variant's start validated; a summary line."""
    config = load_calibrate(path, overrides, plugins)
    _setup(config, Path(path).parent)
    protocol = config.protocol
    return (
        f"{len(config.controllers)} variant(s), budget {config.budget} each, then up to {config.sample.rounds} "
        f"round(s) of {config.sample.points} box samples; protocol: "
        + (f"{protocol.plants} plants × {protocol.budget} evaluations" if protocol else "none")
    ), []


def _plants(setup: Setup, study: ControllerStudy, store: PointStore, phase: str, variant: str) -> list[Plant]:
    """Every complete trial of ``study`` as a plant of ``variant``, its runs read from the point
    store (a told trial's runs are all there)."""
    out = []
    for trial in study.trials(TrialState.COMPLETE):
        entry, world = study.space.candidate(trial.params), study.space.world(trial.params)
        points = [setup.training_point(entry, c, s, trial.number, world=world) for c, s in setup.training]
        ratios = ratios_of([store.load(p.key) for p in points], setup.tune)
        gains = dict(entry.get("tuning", {}))
        out.append(
            Plant(variant, phase, trial.number, dict(trial.params), world, gains, ratios, accepted(ratios, setup.tune.tolerance))
        )
    return out


def _u(parameter: Parameter, value: float) -> float:
    return math.log(value) if parameter.scale == "log" else float(value)


def _from_u(parameter: Parameter, u: float) -> float:
    return math.exp(u) if parameter.scale == "log" else u


def localised_box(space: list[Parameter], near: list[dict[str, float]], margin: float) -> list[Parameter]:
    """The box around ``near`` (parameter values by key): each continuous parameter's range over
    them, at least 5 % of its own range wide, widened by ``margin`` × its width each side and cut to
    its bounds (on its own scale); whole-number and listed parameters keep their whole space."""
    box = []
    for p in space:
        if not p.continuous:
            box.append(p)
            continue
        low, high = _u(p, p.low), _u(p, p.high)
        us = [_u(p, n[p.key]) for n in near]
        a, b = min(us), max(us)
        width = max(b - a, 0.05 * (high - low))
        middle = (a + b) / 2
        a, b = min(a, middle - width / 2), max(b, middle + width / 2)
        box.append(_narrowed(p, max(low, a - margin * width), min(high, b + margin * width)))
    return box


def _narrowed(p: Parameter, u_low: float, u_high: float) -> Parameter:
    """The space's parameter ``p`` on [u_low, u_high] of its own scale, starting in the middle."""
    low, high = _from_u(p, u_low), _from_u(p, u_high)
    low, high = max(low, p.low), min(high, p.high)  # exp(log(x)) may miss x by an ulp
    start = _from_u(p, (u_low + u_high) / 2)
    return p.model_copy(update={"low": low, "high": high, "start": min(max(start, low), high)})


def touching(box: list[Parameter], space: list[Parameter], plants: list[Plant]) -> tuple[list[str], list[str]]:
    """(sides of the box that are not the space's bounds, sides that are) touched by ``plants``,
    each as 'key low' or 'key high'."""
    inner, outer = [], []
    own = {p.key: p for p in space}
    for p in box:
        if not p.continuous or not plants:
            continue
        low, high = _u(p, p.low), _u(p, p.high)
        us = [_u(p, plant.params[p.key]) for plant in plants]
        for side, touched, at_bound in (
            ("low", min(us) - low <= TOUCH * (high - low), math.isclose(p.low, own[p.key].low)),
            ("high", high - max(us) <= TOUCH * (high - low), math.isclose(p.high, own[p.key].high)),
        ):
            if touched:
                (outer if at_bound else inner).append(f"{p.key} {side}")
    return inner, outer


def regions(plants: list[Plant], box: list[Parameter], sampled: int) -> np.ndarray:
    """Region labels (from 1) of ``plants``: single-linkage clusters in the box's unit coordinates at
    twice the spacing of ``sampled`` points in the box's continuous dimensions, n^(−1/d)."""
    if not plants:
        return np.zeros(0, dtype=int)
    if len(plants) == 1:
        return np.ones(1, dtype=int)
    x = unit_coordinates([p.params for p in plants], box)
    threshold = 2.0 * max(sampled, 1) ** (-1.0 / max(x.shape[1], 1))
    return fcluster(linkage(x, "single"), threshold, criterion="distance")


def unit_coordinates(params: list[dict[str, float]], box: list[Parameter]) -> np.ndarray:
    """Each parameter (as sampled: a listed one by its index) on [0, 1] over ``box`` (log where log)."""
    columns = []
    for p in box:
        if p.values is not None:
            columns.append([v[p.key] / (len(p.values) - 1) for v in params])
            continue
        low, high = _u(p, p.low), _u(p, p.high)
        columns.append([(_u(p, v[p.key]) - low) / (high - low) for v in params])
    return np.asarray(columns, dtype=float).T


def _study(
    setup: Setup, label: str, space: list[Parameter], budget: int, location: Path, round_: int
) -> ControllerStudy:
    """A quasi-random study of ``label`` over ``space`` (a box) on the setup's tuned controller, its
    scramble seeded by the round (two rounds' boxes may nearly coincide; one seed would repeat its points)."""
    tuned = TunedController(name=setup.tune.controllers[0].name, label=label, space=space)
    resolved = Space(tuned, setup.spaces[0].entry, {p.key: p.start for p in space}, setup.spaces[0].per)
    sampler = setup.tune.sampler.model_copy(update={"kind": "qmc", "seed": setup.tune.sample.seed + round_})
    name = f"{setup.tune.name}:{label}"
    fingerprint = setup.fingerprint(tuned)
    return open_controller_study(
        location, name, fingerprint, resolved, sampler, budget, from_start=False, resumable=setup.tune.RESUMABLE
    )


@dataclasses.dataclass(frozen=True)
class CalibrationOutcome:
    """What :func:`run_calibrate` did: every plant evaluated, the set it mapped, the plants chosen for the
    protocol, and its results."""

    directory: Path
    """The calibration's directory."""
    plants: list[Plant]
    """Every distinct plant evaluated, accepted or not."""
    maps: list[VariantMap]
    """What the map phase found, per variant."""
    centre: Plant | None
    """The accepted plant nearest the set's centre, or None."""
    chosen: list[Plant]
    """The accepted plants the protocol ran on, the centre first."""
    protocol: Any
    """The protocol's results, or None."""
    evaluated: int
    """Experiments simulated by this call."""
    files: list[Path]
    """The files written."""


def run_calibrate(
    path: str | Path,
    overrides: Sequence[str] = (),
    out: Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    plugins: Sequence[str] = (),
) -> CalibrationOutcome:
    """Run or resume the calibration at ``path``: localise, map the accepted set, run the protocol.

    Parameters
    ----------
    path
        The calibration config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    out
        The output directory; None: ``logs/calibrate/<name>``. Running again resumes there.
    workers
        Run on a Dask LocalCluster of this many worker processes.
    scheduler
        Run on the running Dask cluster at this address.
    progress
        Show a progress bar.
    plugins
        As ``--plugin``.
    """

    path = Path(path)
    job = start_job("calibrate", path, overrides, plugins, out, lambda config: _setup(config, path.parent))
    config, directory, setup = job.config, job.directory, job.prepared
    journal = directory / JOURNAL
    with executor_for(workers, scheduler, directory / "dask-scratch") as (executor, slots, threads):
        evaluations = Evaluations(directory, config.batch_points, executor, slots, threads)
        studies = open_studies(setup, journal, False)
        tune_groups([(setup, studies)], evaluations, progress, f"localise {config.name}")
        plants = [p for s in studies for p in _plants(setup, s, evaluations.store, "localise", s.label)]
        maps, sampled = _map(config, setup, studies, plants, evaluations, journal, progress)
        plants = distinct(plants + sampled)
        good = [p for p in plants if p.accepted]
        centre, chosen = spread(good, config.protocol.plants if config.protocol else 1)
        protocol = None
        if config.protocol is not None and chosen:
            protocol = run_protocol(config, path.parent, directory, chosen, evaluations, progress)
    files = _write_plants(plants, directory / "plants.csv")
    files += write_set_figures(config, plants, maps, directory)
    if centre is not None:
        tuned = protocol.results[0].tuned if protocol is not None else None  # chosen[0] is the centre
        files += write_centre(config, path.parent, centre, tuned, directory / "centre")
    (directory / "calibration.md").write_text(calibration_report(config, plants, maps, centre, chosen, protocol))
    files.append(directory / "calibration.md")
    if protocol is not None:
        files += protocol.files
    return CalibrationOutcome(directory, plants, maps, centre, chosen, protocol, evaluations.simulated, files)


def _map(
    config: CalibrateConfig,
    setup: Setup,
    studies: list[ControllerStudy],
    localising: list[Plant],
    evaluations: Evaluations,
    journal: Path,
    progress: bool,
) -> tuple[list[VariantMap], list[Plant]]:
    """Round after round, every variant's box sampled together; the sampled plants and each variant's map."""
    limit = config.sample.near * math.log1p(config.tolerance)
    spaces = {s.label: s.space.parameters for s in studies}
    boxes: dict[str, list[list[Parameter]]] = {}
    for label, space in spaces.items():
        near = [p.params for p in localising if p.variant == label and p.ratios and _distance(p) <= limit]
        if near:
            boxes[label] = [localised_box(space, near, config.sample.margin)]
    sampled: list[Plant] = []
    state = {label: ([], []) for label in boxes}
    going = set(boxes)
    for round_ in range(config.sample.rounds):
        if not going:
            break
        made = {
            label: _study(setup, f"{label} box {round_ + 1}", boxes[label][-1], config.sample.points, journal, round_)
            for label in sorted(going)
        }
        tune_groups([(setup, list(made.values()))], evaluations, progress, f"map {config.name} round {round_ + 1}")
        for label, study in made.items():
            sampled += _plants(setup, study, evaluations.store, f"box {round_ + 1}", label)
            seen = [p for p in distinct(localising + sampled) if p.variant == label]
            mine = [p for p in seen if p.accepted]
            state[label] = touching(boxes[label][-1], spaces[label], mine)
            # none accepted yet: the next box is around the plants within half the first box's distance
            around = mine or [p for p in seen if p.ratios and _distance(p) <= limit / 2]
            more = not mine or state[label][0] or len(mine) < config.sample.enough
            if around and more and round_ + 1 < config.sample.rounds:
                boxes[label].append(localised_box(spaces[label], [p.params for p in around], config.sample.margin))
            else:
                going.discard(label)
    maps = []
    for label in spaces:
        mine = [p for p in distinct(localising + sampled) if p.variant == label and p.accepted]
        if label not in boxes:
            maps.append(VariantMap(label, [], [], [], 0))
            continue
        inner, outer = state[label]
        count = sum(1 for p in sampled if p.variant == label and inside(p.params, boxes[label][-1]))
        labels = regions(mine, boxes[label][-1], count)
        maps.append(VariantMap(label, boxes[label], outer, inner, int(labels.max()) if len(labels) else 0))
    return maps, sampled


def inside(params: dict[str, float], box: list[Parameter]) -> bool:
    """Whether ``params`` (as sampled) lie in ``box``."""
    return all(not p.continuous or p.low <= params[p.key] <= p.high for p in box)


def distinct(plants: list[Plant]) -> list[Plant]:
    """``plants`` without repeats: a plant (its variant, experiment keys and gains) met again in a
    later phase (a sampler may propose a point twice) counts once, where it was first met."""
    seen, out = set(), []
    for plant in plants:
        key = (plant.variant, json.dumps({**plant.world, **plant.gains}, sort_keys=True))
        if key not in seen:
            seen.add(key)
            out.append(plant)
    return out


def _distance(plant: Plant) -> float:
    return max(abs(math.log(r)) for r in plant.ratios.values())


def _write_plants(plants: list[Plant], path: Path) -> list[Path]:
    keys = sorted({k for p in plants for k in p.world})
    gains = sorted({k for p in plants for k in p.gains})
    targets = sorted({k for p in plants for k in (p.ratios or {})})
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        head = [*keys, *[f"tuning.{k}" for k in gains], *[f"ratio {t}" for t in targets]]
        writer.writerow(["variant", "phase", "trial", *head, "accepted"])
        for p in plants:
            ratios = p.ratios or {}
            values = [p.world.get(k, "") for k in keys] + [p.gains.get(k, "") for k in gains]
            writer.writerow([p.variant, p.phase, p.number, *values, *[ratios.get(t, "") for t in targets], p.accepted])
    return [path]

