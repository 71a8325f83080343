"""The one entry point of an experiment: plan, simulate, record, measure, write the run directory.

``mrrsim run`` is this function and some printing; sweeps (and a tuner) call its parts
(:func:`~mrrsim.experiment.suite.plan`, :func:`~mrrsim.experiment.build.runs`,
:func:`~mrrsim.experiment.suite.run_results`).
"""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

from mrrsim.analysis import Window
from mrrsim.analysis.tables import all_tables
from mrrsim.config import ConfigError
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.recording import SuiteRecorder
from mrrsim.experiment.report import results_document, write_run_figures
from mrrsim.experiment.suite import RunResult, plan, robot_labels, run_batches
from mrrsim.record import new_run_dir, sink_type, write_run


@dataclasses.dataclass
class Outcome:
    """What :func:`run` did: where it wrote, every finished run's result, the tables, and how it ended."""

    directory: Path
    results: list[RunResult]
    table: str
    stopped: str | None
    """None if the suite ran to the end; else why it stopped (an interrupt)."""
    figures: list[Path]
    recordings: list[Path]

    @property
    def failed(self) -> list[RunResult]:
        """Runs that ended early (diverged, or a controller error) with their reasons."""
        return [r for r in self.results if r.failure is not None]


def run(
    config: ExperimentConfig,
    logs: str | Path = "logs",
    record: bool = True,
    figures: bool = True,
    progress: bool = True,
) -> Outcome:
    """Run every robot × controller of ``config`` into a new directory under ``logs``.

    The recordings (``record``, as the config's ``record`` section allows) stream to disk as the
    suite runs. An interruption (Ctrl-C, SIGINT) still finishes every recording up to the last
    tick and writes results.json marked incomplete, with how far each unfinished run got, and
    returns an :class:`Outcome` whose ``stopped`` says so; any other error does the same and
    then propagates. A config that cannot be built (an unknown module, a per-joint list of the
    wrong length, a user law that does not import) raises :class:`ConfigError` before anything
    is written. Figures are drawn only for a suite that finished.
    """
    try:
        planned = plan(config)
        for sink in config.record.sinks if record else []:
            sink_type(sink)
    except ValueError as err:
        raise ConfigError(str(err)) from None
    directory = new_run_dir(Path(logs), config.name)
    recorder = SuiteRecorder(directory, config, None if record else [])
    results: list[RunResult] = []
    stopped = None
    try:
        for batch in run_batches(config, progress, recorder, config.record.block_ticks, planned):
            results += batch
    except KeyboardInterrupt:
        stopped = "interrupted (SIGINT)"
    except BaseException as err:
        stopped = f"stopped by {type(err).__name__}: {err}"
        raise
    finally:
        recorder.close(complete=stopped is None)
        table = _write(config, directory, results, stopped, recorder.recorded_until())
    drawn = write_run_figures(config, results, directory) if figures and stopped is None else []
    return Outcome(directory, results, table, stopped, drawn, list(recorder.paths))


def _write(
    config: ExperimentConfig,
    directory: Path,
    results: list[RunResult],
    stopped: str | None,
    until: dict[tuple[str, str], float],
) -> str:
    """config.yaml, results.json (incomplete runs say how far they got) and table.md; the table."""
    unfinished = {
        key: f"{stopped} at t = {until[key]:.2f} s; recorded up to there"
        if key in until
        else f"{stopped} before it started"
        for key in itertools.product(robot_labels(config), (c.name for c in config.controllers))
    }
    window = Window(config.window.start, config.window.end).describe()
    table = all_tables(results, config.baseline, window) if results else "(no run finished)"
    document = results_document(config, results, complete=stopped is None, unfinished=unfinished)
    write_run(directory, config.model_dump(mode="json", by_alias=True), document, table)
    return table
