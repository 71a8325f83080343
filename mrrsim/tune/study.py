"""One controller's Optuna study, driven by ask and tell in generations.

Generation 0 is one trial, the hand-tuned start; every later generation asks ``population``
candidates together (fewer at the end of the budget), which are evaluated in one lock-step
batch and told together. Each generation gets a fresh sampler seeded by (seed, generation);
what a sampler learns it reads back from the stored trials, and what it keeps in the study's
system attributes (QMC's place in its sequence) is stored with the generation. A generation is asked in memory, on a copy of the stored trials, and each asked trial is
stored whole (parameters and attributes in one storage write), then the generation is marked
asked. A driver that stops mid-generation leaves its trials RUNNING with their parameters; the
next driver evaluates them and tells them. A driver stopped while storing a generation (a few
milliseconds) leaves part of it; the next driver asks that generation again on the same copy,
which gives the same trials, and stores the rest. Either way a resumed study equals an
uninterrupted one.

In shared mode (several drivers on one RDB study) each driver's samplers are also seeded by a
random salt, each driver evaluates only the trials it asked (a killed shared driver's trials
stay RUNNING and count against the budget), and the results are not bit-reproducible.
"""

from __future__ import annotations

import dataclasses
import time
import uuid
from pathlib import Path
from typing import Any

import numpy as np
import optuna
import sqlalchemy.event
import sqlalchemy.exc
from optuna.distributions import BaseDistribution, FloatDistribution, IntDistribution
from optuna.storages.journal import JournalFileBackend
from optuna.trial import FrozenTrial, TrialState

from mrrsim.config.tune import Parameter, SamplerConfig
from mrrsim.tune.samplers import SAMPLERS
from mrrsim.tune.score import Score
from mrrsim.tune.space import Space

optuna.logging.set_verbosity(optuna.logging.WARNING)


def sampler(config: SamplerConfig, generation: int, salt: int = 0, discrete: bool = False) -> optuna.samplers.BaseSampler:
    """Generation ``generation``'s sampler of the registered kind :data:`~mrrsim.tune.samplers.SAMPLERS`
    names, seeded by (seed, generation, salt), or by (seed, salt) for one that continues a sequence
    over the whole study (QMC). TPE uses the constant liar for the candidates asked together."""
    kind = SAMPLERS.resolve(config.kind)
    stream = [config.seed, generation, salt] if kind.per_generation else [config.seed, salt]
    seed = int(np.random.SeedSequence(stream).generate_state(1)[0] >> 1)
    return kind.build(seed, config.population, discrete)


@dataclasses.dataclass(frozen=True)
class Candidate:
    number: int
    params: dict[str, float]


def distribution(parameter: Parameter) -> BaseDistribution:
    """The parameter's Optuna distribution: float, or whole numbers; a list of values is searched as
    the index into it (whole numbers 0 … len − 1), so that CMA-ES and QMC move along it instead of
    drawing it at random beside their search, as they do with a categorical distribution."""
    if parameter.values is not None:
        return IntDistribution(0, len(parameter.values) - 1)
    if parameter.integer:
        return IntDistribution(int(parameter.low), int(parameter.high))
    return FloatDistribution(parameter.low, parameter.high, log=parameter.scale == "log")


class ControllerStudy:
    """The study of one tuned controller: ``budget`` evaluations, asked and told in generations;
    generation 0 is the start alone (``from_start``), else a whole generation."""

    def __init__(
        self,
        study: optuna.Study,
        space: Space,
        config: SamplerConfig,
        budget: int,
        shared: bool = False,
        from_start: bool = True,
    ) -> None:
        self.study, self.space, self.config, self.budget = study, space, config, budget
        self.from_start = from_start
        self.salt = uuid.uuid4().int % 2**32 if shared else 0
        self.driver = uuid.uuid4().hex if shared else "private"
        self.distributions = {p.key: distribution(p) for p in space.parameters}

    @property
    def label(self) -> str:
        return self.space.tuned.tuned_name

    def trials(self, *states: TrialState) -> list[FrozenTrial]:
        return self.study.get_trials(deepcopy=False, states=states or None)

    def used(self) -> int:
        """Evaluations of the budget spent or in flight."""
        return len(self.trials(TrialState.COMPLETE, TrialState.RUNNING))

    def _asked(self) -> dict[str, Any]:
        """This driver's last generation asked whole, and the study's sampler state (Optuna's study
        system attributes, where QMC keeps its place in the sequence) once it was asked."""
        return self.study.user_attrs.get(f"asked:{self.driver}", {"generation": -1, "sampler": {}})

    def _ours(self) -> list[FrozenTrial]:
        return [t for t in self.trials(TrialState.RUNNING) if t.user_attrs["driver"] == self.driver]

    def open(self) -> list[Candidate]:
        """This driver's trials of generations asked whole but never told, to evaluate again."""
        asked = self._asked()["generation"]
        return [Candidate(t.number, dict(t.params)) for t in self._ours() if t.user_attrs["generation"] <= asked]

    def ask(self) -> list[Candidate]:
        """The next generation's candidates (none once the budget is spent); a generation whose
        storing was cut short is asked again, and only its missing trials are stored."""
        asked = self._asked()
        stored = [t for t in self._ours() if t.user_attrs["generation"] > asked["generation"]]
        numbers = {t.number for t in stored}
        before = [t for t in self.trials() if t.number not in numbers]
        generations = [t.user_attrs["generation"] for t in before]
        generation = max(generations, default=-1) + 1
        first = generation == 0 and self.from_start
        count = min(1 if first else self.config.population, self.budget - self.used() + len(stored))
        if count <= 0:
            return []
        discrete = any(isinstance(d, IntDistribution) for d in self.distributions.values())
        draft = optuna.create_study(direction="minimize", sampler=sampler(self.config, generation, self.salt, discrete))
        draft.add_trials(before)  # in memory: the same trial numbers, so the same samples
        for key, value in asked["sampler"].items():
            draft._storage.set_study_system_attr(draft._study_id, key, value)
        if first:
            draft.enqueue_trial(self.space.start)
        for _ in range(count):
            trial = draft.ask(self.distributions)
            trial.set_user_attr("generation", generation)
            trial.set_user_attr("driver", self.driver)
        fresh = draft.get_trials(deepcopy=False)[-count:]
        if [t.params for t in fresh[: len(stored)]] != [t.params for t in stored]:
            raise RuntimeError(f"{self.label}: generation {generation} asked again differs from its stored trials")
        for trial in fresh[len(stored) :]:
            self.study.add_trial(trial)
        state = draft._storage.get_study_system_attrs(draft._study_id)
        self.study.set_user_attr(f"asked:{self.driver}", {"generation": generation, "sampler": state})
        out = [Candidate(t.number, dict(t.params)) for t in self._ours() if t.user_attrs["generation"] == generation]
        over = self.used() - self.budget  # shared mode: another driver asked at the same time
        for candidate in out[len(out) - over :] if over > 0 else []:
            self.study.tell(candidate.number, state=TrialState.FAIL)
        return out[: len(out) - max(over, 0)]

    def tell(self, number: int, result: Score) -> None:
        """Tell ``result``'s value and keep the score itself as the trial's user attribute "score"."""
        score = {"objective": result.objective, "violation": result.violation, "failure": result.failure}
        # by number through the storage: a trial an earlier driver asked has no Trial object here
        trial_id = self.study._storage.get_trial_id_from_study_id_trial_number(self.study._study_id, number)
        self.study._storage.set_trial_user_attr(trial_id, "score", {**score, "feasible": result.feasible})
        self.study.tell(number, result.value)

    def best(self) -> FrozenTrial | None:
        """The feasible trial of least objective (the earliest among equals), or None."""
        feasible = [t for t in self.trials(TrialState.COMPLETE) if score_of(t)["feasible"]]
        return min(feasible, key=lambda t: (score_of(t)["objective"], t.number), default=None)


def score_of(trial: FrozenTrial) -> dict[str, Any]:
    """A told trial's score: objective (None if a run failed), violation, failure, feasible."""
    return trial.user_attrs["score"]


#: The default storage, in the output directory: Optuna's journal, an append-only log of every
#: storage operation that it reads back on resume, and that several processes on one machine may
#: share (a lock file orders their appends). Chosen over SQLite on measurement: Optuna commits once
#: per parameter asked, and at 105 trials of 4-12 parameters SQLite took 5.8 s of storage work
#: against the journal's 2.7 s (scripts/bench_tune.py's study with 0.5 s runs).
JOURNAL = "study.journal"


def storage(location: str | Path) -> optuna.storages.BaseStorage | str:
    """Optuna's storage: a journal file (a Path), or an RDB URL. An SQLite URL gets write-ahead
    logging without a sync per commit (consistent; a power cut may lose the last commits, whose
    trials a resume evaluates again)."""
    if isinstance(location, Path):
        return optuna.storages.JournalStorage(JournalFileBackend(str(_whole_lines(location))))
    if not location.startswith("sqlite:"):
        return location
    rdb = optuna.storages.RDBStorage(location, engine_kwargs={"connect_args": {"timeout": 30}})

    @sqlalchemy.event.listens_for(rdb.engine, "connect")
    def _pragmas(connection, _record) -> None:
        cursor = connection.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute("PRAGMA synchronous=NORMAL")
        cursor.close()

    rdb.engine.dispose()  # the connections made before the listener
    return rdb


def _whole_lines(path: Path) -> Path:
    """``path`` without a torn last line (a write cut short), which would corrupt the next append."""
    if path.exists():
        text = path.read_bytes()
        if text and not text.endswith(b"\n"):
            path.write_bytes(text[: text.rfind(b"\n") + 1])
    return path


def open_study(location: str | Path, name: str, attempts: int = 5) -> optuna.Study:
    """The study ``name`` at ``location`` (see :func:`storage`), created if new. Drivers that
    start together on a new database race to create its tables; the losers retry."""
    for attempt in range(1, attempts):
        try:
            return optuna.create_study(
                storage=storage(location), study_name=name, direction="minimize", load_if_exists=True
            )
        except sqlalchemy.exc.SQLAlchemyError:
            time.sleep(0.2 * attempt)
    return optuna.create_study(storage=storage(location), study_name=name, direction="minimize", load_if_exists=True)
