"""The evaluation engine of tuning and calibration: a tuning config resolved against its base
(:class:`Setup`), experiments through the sweep engine, each stored once (:class:`Evaluations`),
the studies opened or resumed, and generation after generation of every study evaluated in one
set of lock-step batches (:func:`tune_groups`). ``mrrsim tune`` (:mod:`mrrsim.tune.run`),
``mrrsim calibrate`` (:mod:`mrrsim.tune.calibrate`) and the calibration's protocol drive it.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from optuna.trial import TrialState

from mrrsim.config import ConfigError, ExperimentConfig, read_experiment, validate
from mrrsim.config.tune import Condition, Conditions, SamplerConfig, TuneConfig, TunedController
from mrrsim.experiment.rule_export import file_stem
from mrrsim.progress import progress_bar
from mrrsim.robot import RobotReadout
from mrrsim.sweep import Point
from mrrsim.sweep.execute import execute, robot_model
from mrrsim.sweep.points import resolved_base
from mrrsim.sweep.store import PointStore
from mrrsim.tune.score import effort_limits, failed, score
from mrrsim.tune.space import Space, experiment_document, point, resolve_space
from mrrsim.tune.samplers import SAMPLERS
from mrrsim.tune.study import Candidate, ControllerStudy, open_study, score_of


def runs(conditions: Conditions) -> list[tuple[Condition, int]]:
    """Every (condition, seed) of ``conditions``."""
    return [(c, s) for c in conditions.conditions for s in conditions.seeds]


def _world(base: dict[str, Any], condition: Condition, seed: int) -> str:
    """A condition and seed as the experiment they make, controllers aside (to compare them)."""
    document = experiment_document(base, condition, seed, [], "")
    return json.dumps({k: v for k, v in document.items() if k not in ("controllers", "baseline")}, sort_keys=True)


def _check_sampler(config: SamplerConfig) -> None:
    """The sampler is registered, and takes the population asked of it."""
    try:
        kind = SAMPLERS.resolve(config.kind)
    except ValueError as err:
        raise ConfigError(f"sampler.kind: {err}") from None
    if config.population < kind.min_population:
        raise ConfigError(
            f"sampler: {kind.title} needs a population of at least {kind.min_population}, got {config.population}"
        )


class Setup:
    """A tuning config resolved against its base experiment (``directory`` holds the tuning
    file): the search spaces, the training and held-out runs, every start validated on every
    training run and every held-out condition, so that a bad key or condition fails before
    anything runs."""

    def __init__(self, tune: TuneConfig, directory: Path) -> None:
        self.tune = tune
        _check_sampler(tune.sampler)
        base_path = (directory / tune.base).resolve()
        self.base = resolved_base(base_path, tune.set, tune.plugins)
        raw = read_experiment(base_path).get("robots")
        touched = any(k.split(".")[0] == "robots" for k in tune.set)
        # best.yaml's robots: the base's entries (standard names kept), unless ``set`` changed them
        self.robots = self.base["robots"] if touched or not isinstance(raw, list) else raw
        self.config = validate(self.base, ExperimentConfig, str(base_path))
        joints = {RobotReadout.from_model(robot_model(r)).n_joints for r in self.config.robots}
        if len(joints) != 1:
            raise ConfigError(f"{base_path}: the tuned robots must have one number of joints, got {sorted(joints)}")
        self.joints = joints.pop()
        self.spaces = [resolve_space(t, self.config, self.joints, self.base) for t in tune.controllers]
        if tune.held_out is not None and any(space.world(space.start) for space in self.spaces):
            raise ConfigError(
                "held_out: a space with experiment keys (scope: experiment) gives each controller its own world, so "
                "they cannot be compared in one experiment; drop held_out"
            )
        self.entries = {
            c.name: c.model_dump(mode="json", by_alias=True, exclude_none=True) for c in self.config.controllers
        }
        self.baseline = self.config.baseline
        self.training = runs(tune.training)
        self.held_out = [] if tune.held_out is None else runs(tune.held_out)
        trained = {_world(self.base, c, s) for c, s in self.training}
        for c, s in self.held_out:
            if _world(self.base, c, s) in trained:
                raise ConfigError(f"held_out: condition {c.name} with seed {s} is a training condition")
        for space in self.spaces:
            for c, s in self.training:
                self.training_point(space.candidate(space.start), c, s, -1, world=space.world(space.start))
        if self.held_out:  # every held-out condition built now, at the starts: a bad key fails before any run
            self.held_out_points({space.tuned.tuned_name: space.candidate(space.start) for space in self.spaces})

    def fingerprint(self, tuned: TunedController) -> str:
        """What one controller's study searched: the tuning config (less what a resume may change and
        the other tuned controllers, so that a study run alone with --controllers resumes with them),
        its own entry and the base."""
        kept = self.tune.model_dump(mode="json", exclude=set(self.tune.RESUMABLE) | {"controllers"})
        base = {k: v for k, v in self.base.items() if k != "plugins"}  # where they lie is not what is searched
        text = json.dumps([kept, tuned.model_dump(mode="json"), base], sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def training_point(
        self,
        entry: dict[str, Any],
        condition: Condition,
        seed: int,
        trial: int,
        phase: str = "training",
        world: dict[str, Any] | None = None,
    ) -> Point:
        """``entry`` alone on one training run with the experiment keys ``world`` (``phase``
        "baseline": the hand-tuned baseline's)."""
        document = experiment_document(self.base, condition, seed, [entry], entry["name"], world)
        values = {
            "phase": phase,
            "controller": entry["name"],
            "trial": trial,
            "condition": condition.name,
            "seed": seed,
        }
        return point(document, values, f"{entry['name']} (trial {trial}), condition {condition.name}, seed {seed}")

    def baseline_points(self) -> list[Point]:
        """The hand-tuned baseline's training runs, which set the effort limits (none without a constraint)."""
        if self.tune.effort is None:
            return []
        entry = self.entries[self.baseline]
        return [self.training_point(entry, c, s, -1, "baseline") for c, s in self.training]

    def best_documents(self, best: dict[str, dict[str, Any]], worlds: dict[str, dict[str, Any]]) -> dict[str, Any]:
        """By file name: ``best.yaml``, the base with the hand-tuned baseline and every tuned
        controller's best entry; or, where the spaces set experiment keys, ``best-<label>.yaml`` per
        tuned controller, its world with it alone."""
        if not any(worlds.values()):
            document = dict(self.base, name=f"{self.tune.name}-best", robots=self.robots)
            document.update(controllers=[self.entries[self.baseline], *best.values()], baseline=self.baseline)
            return {"best.yaml": document}
        out = {}
        for label, entry in best.items():
            seed = self.base.get("seed", 0)
            document = experiment_document(self.base, Condition(name="best"), seed, [entry], label, worlds[label])
            out[f"best-{file_stem(label)}.yaml"] = dict(document, name=f"{self.tune.name}-{file_stem(label)}")
        return out

    def held_out_points(self, best: dict[str, dict[str, Any]]) -> list[Point]:
        """Per held-out condition and seed, one experiment of the hand-tuned baseline and the tuned
        controllers' hand-tuned entries, then the tuned ones."""
        hand = [self.baseline] + [s.tuned.name for s in self.spaces if s.tuned.name != self.baseline]
        controllers = [self.entries[name] for name in hand] + list(best.values())
        return [
            point(
                experiment_document(self.base, c, s, controllers, self.baseline),
                {"phase": "held_out", "condition": c.name, "seed": s},
                f"held-out condition {c.name}, seed {s}",
            )
            for c, s in self.held_out
        ]


class Evaluations:
    """Experiments through the sweep engine, each stored once, each use logged."""

    def __init__(self, directory: Path, batch_points: int, executor, slots: int, threads: int | None) -> None:
        self.store = PointStore(directory / "points")
        self.log = directory / "evaluations.jsonl"
        self.batch_points, self.executor, self.slots, self.threads = batch_points, executor, slots, threads
        self.simulated = 0

    def _write(self, entries: list[dict[str, Any]]) -> None:
        with self.log.open("a") as f:
            f.writelines(json.dumps(e) + "\n" for e in entries)

    def run(self, points: list[Point], on_point=None) -> list[dict[str, Any]]:
        """Every point's record, in order; those not stored are simulated. The log takes each
        point's values (its phase first) and key."""
        users: dict[str, list[Point]] = {}
        for p in points:
            users.setdefault(p.key, []).append(p)
        stored = {key: self.store.load(key) for key in users}
        entry = lambda p, cached, status: {**p.values, "key": p.key, "cached": cached, "status": status}  # noqa: E731
        self._write([entry(p, True, stored[p.key]["status"]) for p in points if stored[p.key] is not None])
        todo = [ps[0] for key, ps in users.items() if stored[key] is None]

        def done(record: dict[str, Any]) -> None:
            stored[record["key"]] = record
            self._write([entry(p, False, record["status"]) for p in users[record["key"]]])
            self.simulated += 1
            if on_point is not None:
                on_point(len(users[record["key"]]))

        if todo:
            execute(todo, self.store, self.batch_points, self.executor, self.slots, self.threads, on_point=done)
        return [stored[p.key] for p in points]


def open_studies(setup: Setup, location: str | Path, shared: bool) -> list[ControllerStudy]:
    """Each tuned controller's study at ``location``, created or resumed."""
    return [
        open_controller_study(
            location, f"{setup.tune.name}:{space.tuned.tuned_name}", setup.fingerprint(space.tuned), space,
            setup.tune.sampler, setup.tune.budget, shared, resumable=setup.tune.RESUMABLE,
        )
        for space in setup.spaces
    ]


def open_controller_study(
    location: str | Path,
    name: str,
    fingerprint: str,
    space: Space,
    sampler: SamplerConfig,
    budget: int,
    shared: bool = False,
    from_start: bool = True,
    resumable: frozenset[str] = TuneConfig.RESUMABLE,
) -> ControllerStudy:
    """The study ``name`` at ``location``, created or resumed; one made with another search (its
    stored ``fingerprint`` differs) is refused, naming the keys that may change on resume
    (``resumable``: the config class's ``RESUMABLE``)."""
    study = open_study(location, name)
    stored = study.user_attrs.get("fingerprint")
    if stored is None:
        study.set_user_attr("fingerprint", fingerprint)
    elif stored != fingerprint:
        raise ConfigError(
            f"{location}: study {study.study_name} was run with another tuning config or base (only "
            f"{', '.join(sorted(resumable))} may change on resume); give --out for a new study"
        )
    return ControllerStudy(study, space, sampler, budget, shared, from_start)


def tune_groups(
    groups: list[tuple[Setup, list[ControllerStudy]]], evaluations: Evaluations, progress: bool, desc: str
) -> None:
    """Generation after generation until every budget is spent: the trials this driver left open
    first, then each study's next generation, all the groups' evaluated together (one set of
    lock-step batches) and told. A group is a setup (its base, training runs and effort limits)
    and its studies."""
    everything = [s for _, studies in groups for s in studies]
    told = sum(len(s.trials(TrialState.COMPLETE)) for s in everything)
    total = sum(s.budget for s in everything)
    with progress_bar(total=total, initial=told, unit="eval", desc=desc, disable=not progress) as bar:
        pending = {id(s): s.open() for s in everything}
        limits: list[list | None] = [None] * len(groups)
        while True:
            batches = [[(s, c) for s in studies for c in (pending.pop(id(s), None) or s.ask())] for _, studies in groups]
            if not any(batches):
                return
            limits = _evaluate_generation([setup for setup, _ in groups], evaluations, batches, limits)
            bar.update(sum(map(len, batches)))
            if len(everything) <= 6:
                bar.set_postfix({s.label: _short(s.best()) for s in everything}, refresh=False)


def _short(best) -> str:
    return "–" if best is None else f"{score_of(best)['objective']:.3g}"


def _evaluate_generation(
    setups: list[Setup],
    evaluations: Evaluations,
    batches: list[list[tuple[ControllerStudy, Candidate]]],
    limits: list[list | None],
) -> list[list | None]:
    """Every candidate of every setup's batch on its training runs, in one set of lock-step
    batches, then told. A setup whose ``limits`` are None has its baseline's training runs join
    (so that its first generation is no smaller a batch than the others), and they set its effort
    limits, returned."""
    points: list[Point] = []
    owned: list[tuple[ControllerStudy, Candidate, slice | str, int]] = []
    firsts: dict[int, slice] = {}
    for g, (setup, batch) in enumerate(zip(setups, batches)):
        if limits[g] is None and batch:
            baseline = setup.baseline_points()
            firsts[g] = slice(len(points), len(points) + len(baseline))
            points += baseline
        for study, candidate in batch:
            entry, world = study.space.candidate(candidate.params), study.space.world(candidate.params)
            try:
                mine = [setup.training_point(entry, c, s, candidate.number, world=world) for c, s in setup.training]
            except ConfigError as err:
                owned.append((study, candidate, f"invalid candidate: {err}", g))
                continue
            owned.append((study, candidate, slice(len(points), len(points) + len(mine)), g))
            points += mine
    records = evaluations.run(points)
    limits = list(limits)
    for g, where in firsts.items():
        effort, training = setups[g].tune.effort, setups[g].training
        limits[g] = [effort_limits(effort, r) for r in records[where]] if effort else [{}] * len(training)
    for study, candidate, where, g in owned:
        result = failed(where) if isinstance(where, str) else score(records[where], limits[g], setups[g].tune.objective)
        study.tell(candidate.number, result)
    return limits
