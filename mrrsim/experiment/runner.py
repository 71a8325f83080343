"""The one entry point of an experiment: plan, simulate, record, measure, write the run directory.

``mrrsim run`` is this function and some printing; sweeps (and a tuner) call its parts
(:func:`~mrrsim.experiment.suite.plan`, :func:`~mrrsim.experiment.build.runs`,
:func:`~mrrsim.experiment.suite.run_results`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import yaml

from mrrsim.analysis import Window
from mrrsim.analysis.tables import all_tables
from mrrsim.config import ConfigError
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.checkpoint import Checkpoint
from mrrsim.experiment.recording import RESERVE, SuiteRecorder
from mrrsim.experiment.report import write_run_figures
from mrrsim.experiment.suite import RunResult, SuiteBatch, plan, run_batches
from mrrsim.experiment.thesis_world import thesis_robots
from mrrsim.record import new_run_dir, sink_type
from mrrsim.record.files import MiB, check_output, write_atomic
from mrrsim.record.interrupts import deferred_interrupt
from mrrsim.robot import RobotReadout

#: What figures and tables take per robot, bytes (the paper suite's: 1.3 MB), rounded up.
FIGURES_PER_ROBOT = 2 * MiB


@dataclasses.dataclass
class Outcome:
    """What :func:`run` did: where it wrote, every finished run's result, the tables, and how it ended.

    Parameters
    ----------
    directory
        The run directory.
    results
        Every finished run's result, in config order.
    table
        Tables 4.3/4.4's layout, as printed.
    stopped
        None, or why the suite stopped early (interrupted).
    figures
        The figures written.
    recordings
        The recordings written.
    lost
        What could not be written (a full disk).
    """

    directory: Path
    results: list[RunResult]
    table: str
    stopped: str | None
    """None if the suite ran to the end; else why it stopped (an interrupt)."""
    figures: list[Path]
    recordings: list[Path]
    lost: list[str] = dataclasses.field(default_factory=list)
    """What the run could not write (a full disk): empty if every output is whole."""

    @property
    def failed(self) -> list[RunResult]:
        """Runs that ended early (diverged, or a controller error) with their reasons."""
        return [r for r in self.results if r.failure is not None]


def output_estimate(config: ExperimentConfig, batches: list[SuiteBatch], sinks: list[str], figures: bool) -> int:
    """About how many bytes the run writes: its recordings (:attr:`~mrrsim.record.sinks.SinkType.bytes_per_tick`
    per tick and joint), its figures, and the reserve its last files need."""
    per_tick = sum(sink_type(s).bytes_per_tick for s in sinks)
    joints = sum(RobotReadout.from_model(b.models[0]).n_joints * len(b.runs) for b in batches)
    return (
        int(config.sim.n_ticks * joints * per_tick)
        + (FIGURES_PER_ROBOT * len(config.robots) if figures else 0)
        + RESERVE
    )


def run(
    config: ExperimentConfig,
    logs: str | Path = "logs",
    record: bool = True,
    figures: bool = True,
    progress: bool = True,
) -> Outcome:
    """Run every robot × controller of ``config`` into a new directory under ``logs``.

    Before anything runs: a config that cannot be built (an unknown module, a per-joint list of
    the wrong length, a user law that does not import) raises :class:`ConfigError`, and a
    ``logs`` that cannot be written, or whose file system has less room than the run's
    :func:`output_estimate`, raises :class:`~mrrsim.record.files.OutputError`.

    The recordings (``record``, as the config's ``record`` section allows) stream to disk as the
    suite runs, and results.json is rewritten after every block (:mod:`mrrsim.experiment.checkpoint`),
    so that a killed run leaves its metrics up to its last block. An interruption (Ctrl-C,
    SIGINT) still finishes every recording up to the last tick and writes results.json marked
    incomplete, with how far each unfinished run got, and returns an :class:`Outcome` whose
    ``stopped`` says so; any other error does the same and then propagates. A write that fails
    mid-run (a full disk) stops the recordings and is listed in ``lost``; the simulation goes on
    to its end and its metrics are kept. Figures are drawn only for a suite that finished.

    Parameters
    ----------
    config
        The experiment.
    logs
        The directory the run directory is made in.
    record
        Write the recordings (``record.sinks``).
    figures
        Draw the figures.
    progress
        Show a progress bar.
    """
    sinks = list(config.record.sinks) if record else []
    try:
        planned = plan(config)
        for sink in sinks:
            sink_type(sink)
    except ValueError as err:
        raise ConfigError(str(err)) from None
    needed = output_estimate(config, planned[1], sinks, figures)
    check_output(Path(logs), needed, f"{', '.join(sinks) or 'no'} recordings, figures and results")
    directory = new_run_dir(Path(logs), config.name)
    document = config.model_dump(mode="json", by_alias=True)
    write_atomic(directory / "config.yaml", yaml.safe_dump(document, sort_keys=False, allow_unicode=True))
    recorder = SuiteRecorder(directory, config, sinks)
    checkpoint = Checkpoint(directory, config)
    checkpoint.write()  # a run killed before its first block still says what it was

    def on_block(batch: SuiteBatch, block, metrics) -> None:
        # Both get the block, or neither; the recordings first, so that results.json never claims
        # more than the files hold (a kill between the two leaves the files a block ahead).
        with deferred_interrupt():
            recorder(batch, block)
            checkpoint.update(batch, block, metrics)

    stopped = None
    try:
        for batch in run_batches(config, progress, on_block, config.record.block_ticks, planned):
            checkpoint.finish(batch)
    except KeyboardInterrupt:
        stopped = "interrupted (SIGINT)"
    except BaseException as err:
        stopped = f"stopped by {type(err).__name__}: {err}"
        raise
    finally:
        recorder.close(complete=stopped is None)
        written = checkpoint.write(stopped, recorded=bool(sinks) and recorder.stopped is None)
        table, table_error = _write_table(config, directory, checkpoint.results)
    lost = [recorder.stopped] if recorder.stopped else []
    lost += [] if written else [f"results.json could not be written: {checkpoint.error}"]
    lost += [table_error] if table_error else []
    drawn = []
    if figures and stopped is None:
        try:
            drawn = write_run_figures(config, checkpoint.results, directory)
        except OSError as err:
            lost.append(f"figures could not be written: {err}")
    return Outcome(directory, checkpoint.results, table, stopped, drawn, list(recorder.paths), lost)


def _write_table(config: ExperimentConfig, directory: Path, results: list[RunResult]) -> tuple[str, str | None]:
    """table.md; the table, and why table.md could not be written (None if it was)."""
    window = Window(config.window.start, config.window.end or config.sim.duration).describe()
    table = all_tables(results, config.baseline, window, thesis_robots(config)) if results else "(no run finished)"
    try:
        write_atomic(directory / "table.md", table + "\n")
    except OSError as err:
        return table, f"table.md could not be written: {err}"
    return table, None
