"""Run an experiment suite: each robot's controllers in one lock-step batch, then the metrics."""

from __future__ import annotations

import copy
import dataclasses
import functools
import itertools
import math
import sys
from pathlib import Path
from typing import Callable, Iterator, Sequence

import mujoco
from tqdm import tqdm

from mrrsim.analysis import Metrics, Window
from mrrsim.analysis.streaming import IntervalMetrics, StreamingMetrics
from mrrsim.config import load_experiment
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.build import robot_description, robot_model, runs
from mrrsim.progress import TickCounter, progress_bar
from mrrsim.robot import RobotReadout
from mrrsim.sim import Run, Trace, simulate
from mrrsim.sim.compiled import COLD_MESSAGE, cold_cache


@dataclasses.dataclass
class RunResult:
    """One robot × controller run: its metrics, or why it failed (then ``metrics`` is None).

    ``robot`` is the config's label: the standard robot's name, or an inline robot's name.

    Parameters
    ----------
    robot
        The robot's label: the standard robot's name, or an inline robot's name.
    controller
        The controller's name.
    trace
        The run's trace.
    metrics
        Its metrics over the window, or None if it failed.
    failure
        None, or why the run failed.
    intervals
        Metrics per interval (``analysis.intervals_s``), or None.
    """

    robot: str
    controller: str
    trace: Trace
    metrics: Metrics | None
    failure: str | None
    intervals: IntervalMetrics | None = None


def structure(model) -> tuple[int, ...]:
    """What MjData's layout depends on: models with equal keys can share one Batch."""
    return (
        model.nq,
        model.nv,
        model.nu,
        model.na,
        model.nbody,
        model.njnt,
        model.ngeom,
        model.nsite,
        model.neq,
        model.nsensordata,
    )


@dataclasses.dataclass
class SuiteBatch:
    """One lock-step batch of a suite: robots of one model structure, all their runs."""

    robot_indices: list[int]
    models: list  # one MjModel per run
    runs: list[Run]
    pairs: list[tuple[int, int]]  # (robot index, controller index) per run, in the runs' order


BlockObserver = Callable[[SuiteBatch, list[Trace], list[StreamingMetrics]], None]
"""Called with a batch, a block of its runs' traces and the runs' streaming metrics (fed the block)."""


def robot_labels(config: ExperimentConfig) -> list[str]:
    """Each robot's label: the standard robot's name, or an inline robot's name."""
    return [item if isinstance(item, str) else item.name for item in config.robots]


def check_experiment(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check of an experiment: its robots and controllers built (:func:`plan`),
    so that errors pydantic cannot see show too; a summary line."""
    config = load_experiment(path, overrides, plugins)
    plan(config)
    return (
        f"{len(config.robots)} robot(s) × {len(config.controllers)} controller(s), {config.sim.duration:g} s at "
        f"{1 / config.sim.control_period:g} Hz control, {config.sim.physics_dt * 1e3:g} ms physics"
    ), []


def plan(config: ExperimentConfig) -> tuple[list[str], list[SuiteBatch]]:
    """Everything a suite needs before it simulates: robot labels, and its batches with their
    models and controllers built. Any error in the config that pydantic cannot see (an unknown
    engine, a per-joint list of the wrong length, a user controller that does not import)
    surfaces here, before anything runs."""
    descriptions = [robot_description(item) for item in config.robots]
    labels = robot_labels(config)
    models = [copy.copy(robot_model(d)) for d in descriptions]
    by_structure: dict[tuple[int, ...], list[int]] = {}
    for r_index, model in enumerate(models):
        by_structure.setdefault(structure(model), []).append(r_index)
    batches = []
    for robot_indices in by_structure.values():
        n_joints = RobotReadout.from_model(models[robot_indices[0]]).n_joints
        planned = runs([(config, robot_indices)], n_joints)
        batches.append(
            SuiteBatch(
                robot_indices,
                [models[p.robot] for p in planned],
                [p.run for p in planned],
                [(p.robot, p.controller) for p in planned],
            )
        )
    return labels, batches


def streaming_metrics(
    config: ExperimentConfig, pairs: list[tuple[int, int]], models: list[mujoco.MjModel]
) -> list[StreamingMetrics]:
    """One :class:`StreamingMetrics` per (robot index, controller index) run on its model, over the
    config's window and intervals, counting the ticks at the model's torque limits."""
    window = Window(config.window.start, config.window.end)
    readouts = [RobotReadout.from_model(model) for model in models]
    return [
        StreamingMetrics(r.n_joints, window, config.window.interval, config.controllers[c].theta0, r.torque_limit)
        for (_, c), r in zip(pairs, readouts)
    ]


def keep_every(config: ExperimentConfig) -> int:
    """Every how many ticks a run's kept trace holds, so that it has at most ``record.trace_points`` ticks."""
    return max(1, math.ceil(config.sim.n_ticks / config.record.trace_points))


def run_results(
    config: ExperimentConfig, pairs: list[tuple[int, int]], traces: list[Trace], streamed: list[StreamingMetrics]
) -> list[RunResult]:
    """Each (robot index, controller index) run's metrics over the config's window, or why it
    failed, in config order (robot by robot, controller by controller)."""
    labels = robot_labels(config)
    results = []
    for (r_index, c_index), trace, m in sorted(zip(pairs, traces, streamed), key=lambda run: run[0]):
        failure, window_metrics = trace.failure, None
        if failure is None:
            try:
                window_metrics = m.metrics()
            except ValueError as err:
                failure = str(err)
        name = config.controllers[c_index].name
        results.append(RunResult(labels[r_index], name, trace, window_metrics, failure, m.intervals()))
    return results


def run_batches(
    config: ExperimentConfig,
    progress: bool = True,
    on_block: BlockObserver | None = None,
    block_ticks: int = 3000,
    planned: tuple[list[str], list[SuiteBatch]] | None = None,
) -> Iterator[list[RunResult]]:
    """Simulate the suite batch by batch, yielding each batch's results as it finishes.

    ``on_block(batch, traces, metrics)`` receives every ``block_ticks`` ticks of the batch's runs
    while they run (see :func:`~mrrsim.sim.simulate`), with the runs' streaming metrics already
    fed them, so that a recorder can stream them and a checkpoint keep the metrics so far; a caller
    that is interrupted keeps the batches already yielded. ``planned`` is :func:`plan`'s result,
    for a caller that planned first to report config errors before anything runs.
    """
    settings = config.sim
    labels, batches = plan(config) if planned is None else planned
    if progress and cold_cache():
        tqdm.write(COLD_MESSAGE, file=sys.stderr)
    with progress_bar(total=settings.n_ticks * len(batches), unit="tick", disable=not progress, desc=config.name) as bar:
        on_tick = TickCounter(bar)
        for batch in batches:
            bar.set_postfix_str(", ".join(labels[r] for r in batch.robot_indices))
            streamed = streaming_metrics(config, batch.pairs, batch.models)
            sink = functools.partial(_hand_on, batch, streamed, on_block)
            traces = simulate(
                batch.models,
                batch.runs,
                settings,
                config.sim.threads,
                on_tick,
                sink,
                block_ticks=block_ticks,
                keep_every=keep_every(config),
            )
            yield run_results(config, batch.pairs, traces, streamed)


def feed(streamed: list[StreamingMetrics], block: list[Trace]) -> None:
    """A block of ticks of every run into that run's metrics."""
    for m, trace in zip(streamed, block):
        m.add(trace)


def _hand_on(batch: SuiteBatch, streamed: list[StreamingMetrics], on_block, block: list[Trace]) -> None:
    """A block of the batch's runs: into their metrics, then to ``on_block`` (a recorder, a checkpoint)."""
    feed(streamed, block)
    if on_block is not None:
        on_block(batch, block, streamed)


def run_suite(
    config: ExperimentConfig,
    progress: bool = True,
    on_block: BlockObserver | None = None,
    block_ticks: int = 3000,
) -> list[RunResult]:
    """Every robot × controller of ``config``, in config order.

    Robots that share a model structure (the parallel and perpendicular robots do) run in one
    lock-step batch, with their PD and TSK controllers in one vectorised controller group.

    Parameters
    ----------
    config
        The experiment.
    progress
        Show a progress bar.
    on_block
        Receives each block of ticks of every run (for a recorder); None: nothing.
    block_ticks
        Ticks per block.
    """
    order = {
        (label, c.name): i for i, (label, c) in enumerate(itertools.product(robot_labels(config), config.controllers))
    }
    done = [r for results in run_batches(config, progress, on_block, block_ticks) for r in results]
    return sorted(done, key=lambda r: order[r.robot, r.controller])
