"""``mrrsim tune``: equal-budget tuning of several controllers in closed loop, then their
comparison, tuned and hand-tuned, on held-out conditions.

Output directory (``logs/tune/<name>/`` unless given): ``study.journal`` (the Optuna studies, one
per controller, in Optuna's journal file), ``tune.yaml`` (the tuning config as run), ``points/`` (every evaluated
experiment, as a sweep stores its points), ``evaluations.jsonl`` (which experiment was run, or
found stored, for which phase, controller, trial, condition and seed), ``best.yaml``,
``summary.md``, ``held_out/results.csv`` and ``.parquet``, ``convergence.png`` and
``slices_<controller>.png``. Running the same command again resumes the study.

Each generation of every controller is evaluated in one lock-step batch set through the sweep
engine (:func:`mrrsim.sweep.execute.execute`), in-process or on Dask.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable, Sequence

from optuna.trial import TrialState

from mrrsim.config.kinds import load_config
from mrrsim.progress import progress_bar
from mrrsim.sweep.job import start_job
from mrrsim.config.tune import Objective, TuneConfig
from mrrsim.sweep.run import executor_for
from mrrsim.sweep.table import rows, write_tables
from mrrsim.tune.report import (
    StudySummary,
    export_rule_bases,
    held_out_table,
    training_table,
    write_best,
    write_figures,
)
from mrrsim.tune.engine import Evaluations, Setup, open_studies, runs, tune_groups
from mrrsim.tune.study import JOURNAL, ControllerStudy, score_of

@dataclasses.dataclass(frozen=True)
class TuneOutcome:
    """What :func:`run_tune` did: where it wrote, each study's summary, the fairness rule as stated, and how
    many runs it simulated."""

    directory: Path
    """The study's directory."""
    summaries: list[StudySummary]
    """Each tuned controller's study."""
    fairness: str
    """The fairness rule, as ``summary.md`` states it."""
    evaluated: int
    """Experiments simulated by this call (the others were found stored)."""
    files: list[Path]
    """The files written."""


def load_tune(
    path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = (), controllers: Sequence[str] = ()
) -> TuneConfig:
    """The tuning config at ``path`` with ``--set`` overrides and ``--plugin`` names, its tuned
    ``controllers`` cut to those named (by name or label).

    Parameters
    ----------
    path
        The tuning config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    controllers
        Keep only these tuned controllers; empty: all.
    """
    return load_config("tune", path, overrides, plugins, controllers=controllers)


def check_tune(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check: every start validated on every training run; a summary line and
    what is valid but likely not meant."""
    tune = load_tune(path, overrides, plugins)
    setup = Setup(tune, Path(path).parent)
    return (
        f"{len(tune.controllers)} controller(s) tuned, budget {tune.budget} each, {len(setup.training)} training and "
        f"{len(setup.held_out)} held-out run(s) per controller"
    ), tune.warnings()


def _summary(study: ControllerStudy) -> StudySummary:
    trials = study.trials(TrialState.COMPLETE)
    scores = [score_of(t) for t in trials]
    best = study.best()
    start = next((s for t, s in zip(trials, scores) if t.user_attrs.get("generation") == 0), None)
    return StudySummary(
        label=study.label,
        evaluations=len(trials),
        feasible=sum(s["feasible"] for s in scores),
        start_objective=start["objective"] if start and start["feasible"] else None,
        best_objective=None if best is None else score_of(best)["objective"],
        best_number=None if best is None else best.number,
        best_params=None if best is None else dict(best.params),
        history=[(s["objective"], s["feasible"]) for s in scores],
        params=[(dict(t.params), s["objective"], s["feasible"]) for t, s in zip(trials, scores)],
    )


def fairness(tune: TuneConfig, shared: bool) -> str:
    effort = tune.effort
    if effort is None:
        rule = "any effort"
    elif effort.ratio is not None:
        rule = f"each joint's RMS torque ≤ {effort.ratio:g} × the hand-tuned baseline's in the same training run"
    else:
        rule = f"each joint's RMS torque ≤ {effort.absolute_nm:g} N·m in every training run"
    text = (
        f"Fairness: every controller had the same budget of {tune.budget} evaluations (its hand-tuned start "
        f"included), the same sampler ({tune.sampler.kind}, seed {tune.sampler.seed}, {tune.sampler.population} "
        f"candidates per generation) and the same training runs ({len(runs(tune.training))}); feasible: {rule}, "
        f"and no run failed. Objective: {objective_text(tune.objective)}."
    )
    if shared:
        text += " Several drivers may have shared this study (a storage URL was given): not bit-reproducible."
    return text


def objective_text(objective: Objective) -> str:
    if objective.targets is None:
        what = f"the {objective.reduce} of {objective.metric} over robots and joints"
    else:
        targets = ", ".join(f"{t.label} {t.value:g}" for t in objective.targets)
        what = f"the {objective.reduce} over the targets ({targets}) of |log({objective.metric} / target)|"
    return f"the mean over the training runs of {what}"


def run_tune(
    path: str | Path,
    overrides: Sequence[str] = (),
    out: Path | None = None,
    storage: str | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    plugins: Sequence[str] = (),
    controllers: Sequence[str] = (),
    on_warning: Callable[[str], None] = lambda text: None,
) -> TuneOutcome:
    """Run or resume the tuning study at ``path`` (``mrrsim tune``), then evaluate on the held-out
    conditions.

    Parameters
    ----------
    path
        The tuning config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    out
        The output directory; None: ``logs/tune/<name>``. Running again resumes there.
    storage
        An Optuna RDB URL shared by several drivers; None: ``study.journal`` in ``out``, one driver.
    workers
        Evaluate on a Dask LocalCluster of this many worker processes.
    scheduler
        Evaluate on the running Dask cluster at this address (``tcp://HOST:PORT``).
    progress
        Show a progress bar.
    plugins
        As ``--plugin``: modules or ``.py`` files loaded first (a resume loads the saved
        ``tune.yaml``'s plugins by itself).
    controllers
        Tune only these of the config's controllers (by name or label); empty: all.
    on_warning
        Hears what is valid but likely not meant (:meth:`TuneConfig.warnings`) before anything runs.
    """
    path = Path(path)
    shared = storage is not None

    def prepare(tune: TuneConfig) -> Setup:
        for warning in tune.warnings():
            on_warning(warning)
        return Setup(tune, path.parent)

    def studies_of(tune: TuneConfig, directory: Path, setup: Setup) -> list[ControllerStudy]:
        return open_studies(setup, storage or directory / JOURNAL, shared)

    job = start_job("tune", path, overrides, plugins, out, prepare, studies_of, controllers=controllers)
    tune, directory, setup, studies = job.config, job.directory, job.prepared, job.opened
    with executor_for(workers, scheduler, directory / "dask-scratch") as (executor, slots, threads):
        evaluations = Evaluations(directory, tune.batch_points, executor, slots, threads)
        tune_groups([(setup, studies)], evaluations, progress, f"tune {tune.name}")
        summaries = [_summary(s) for s in studies]
        found = [(study, summary) for study, summary in zip(studies, summaries) if summary.best_params is not None]
        best = {summary.label: study.space.candidate(summary.best_params) for study, summary in found}
        worlds = {summary.label: study.space.world(summary.best_params) for study, summary in found}
        held = setup.held_out_points(best) if tune.held_out is not None else []
        with progress_bar(total=len(held), unit="run", desc="held-out", disable=not progress or not held) as held_bar:
            records = evaluations.run(held, on_point=held_bar.update)

    text = fairness(tune, shared)
    files = [] if shared else [directory / JOURNAL]
    header = f"mrrsim tune {path}: the hand-tuned baseline and every tuned controller at its best training parameters."
    exported: list[str] = []
    for name, document in setup.best_documents(best, worlds).items():
        files.append(write_best(document, directory / name, f"{header}\n{text}"))
        written, notes = export_rule_bases(files[-1], list(best), directory)
        files += written
        exported += notes
    sections = [f"# tune {tune.name}", text, "## Training (the objective, lower is better)", training_table(summaries)]
    if exported:
        sections += ["## Rule bases as MATLAB .fis (mrrsim export-fis)", "\n".join(exported)]
    if tune.held_out is not None:
        (directory / "held_out").mkdir(exist_ok=True)
        files += write_tables(rows(records, ["condition", "seed"]), directory / "held_out")
        conditions = [c.name for c in tune.held_out.conditions]
        sections += ["## Held-out conditions", held_out_table(records, conditions, setup.joints)]
    (directory / "summary.md").write_text("\n\n".join(sections) + "\n")
    files.append(directory / "summary.md")
    files += write_figures(summaries, {s.label: s.space.parameters for s in studies}, directory)
    return TuneOutcome(directory, summaries, text, evaluations.simulated, files)
