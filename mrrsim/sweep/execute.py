"""Running a sweep: its points in lock-step batches, dispatched through a
``concurrent.futures`` Executor (in-process, or Dask's), each point's result stored as soon as
its batch returns.

A point's robots are split by model structure into parts; parts of all points that share a
structure and loop timing are cut into batches of ``batch_points`` parts, and each batch is one
task: one :func:`~mrrsim.sim.simulate` call, every run on its own model (``Batch.set_models``),
the PD and TSK controllers of all its points in one vectorised group where their configs allow
(:func:`~mrrsim.experiment.build.runs`). Tasks carry configs as plain documents, so any
process, local or remote, can run them.

Plant parameters reach each run through its own compiled model rather than through
``Batch.expand()`` of single fields: the two exclude each other in ``mujoco.batch`` (the loop
already gives every run its model, for payload changes), and compiling the module description
keeps one place that knows what a parameter changes (a gear ratio moves the motor's command
range and the reflected rotor inertia too). Compiled models are cached per description, so a
sweep compiles each distinct robot once per process.
"""

from __future__ import annotations

import concurrent.futures as cf
import functools
import math
import time

from collections.abc import Callable
from typing import Any

from mrrsim.config import ExperimentConfig
from mrrsim.experiment.build import robot_model, runs
from mrrsim.experiment.report import run_entries
from mrrsim.experiment.suite import feed, run_results, streaming_metrics, structure
from mrrsim.robot import RobotReadout
from mrrsim.sim import simulate
from mrrsim.sweep.points import Point
from mrrsim.sweep.store import PointStore

Part = tuple[str, dict[str, Any], list[int]]
"""(point key, experiment config as a JSON document, robot indices) — one task's unit."""


def run_batch(parts: list[Part], threads: int | None = None) -> list[dict[str, Any]]:
    """The task: simulate the parts in one lock-step batch and return, per part, its key, robot
    indices, runs (as in results.json: metrics, PIm, failure) and seconds spent. ``threads``
    None takes the configs' ``sim.threads``."""
    started = time.perf_counter()
    configs = [ExperimentConfig.model_validate(document) for _, document, _ in parts]
    compiled = [{r: robot_model(config.robots[r]) for r in robots} for config, (_, _, robots) in zip(configs, parts)]
    n_joints = RobotReadout.from_model(next(iter(compiled[0].values()))).n_joints
    planned = runs([(config, robots) for config, (_, _, robots) in zip(configs, parts)], n_joints)
    settings = configs[0].sim
    models = [compiled[p.part][p.robot] for p in planned]
    streamed = [streaming_metrics(configs[p.part], [(p.robot, p.controller)], [m])[0] for p, m in zip(planned, models)]
    traces = simulate(
        models, [p.run for p in planned], settings, threads, on_block=functools.partial(feed, streamed), keep_every=None
    )
    out = []
    seconds = (time.perf_counter() - started) / len(parts)
    for k, (config, (key, _, robots)) in enumerate(zip(configs, parts)):
        mine = [i for i, p in enumerate(planned) if p.part == k]
        results = run_results(
            config,
            [(planned[i].robot, planned[i].controller) for i in mine],
            [traces[i] for i in mine],
            [streamed[i] for i in mine],
        )
        out.append({"key": key, "robots": robots, "runs": run_entries(config, results), "seconds": seconds})
    return out


def batches(todo: list[Point], batch_points: int, spread: int = 1) -> list[list[Part]]:
    """The tasks for ``todo``: parts grouped by model structure and loop timing, in point order,
    at most ``batch_points`` parts each, and small enough that each such group gives at least
    ``spread`` tasks (so that every worker of a cluster gets some)."""
    by_structure_and_timing: dict[str, list[Part]] = {}
    for point in todo:
        config = point.config
        by_structure: dict[tuple[int, ...], list[int]] = {}
        for r, item in enumerate(config.robots):
            by_structure.setdefault(structure(robot_model(item)), []).append(r)
        timing = config.sim.model_dump_json(exclude={"threads"})
        document = config.model_dump(mode="json", by_alias=True)
        for shape, robots in by_structure.items():
            by_structure_and_timing.setdefault(f"{shape}|{timing}", []).append((point.key, document, robots))
    out = []
    for group in by_structure_and_timing.values():
        size = max(1, min(batch_points, math.ceil(len(group) / spread)))
        out += [group[i : i + size] for i in range(0, len(group), size)]
    return out


class InlineExecutor(cf.Executor):
    """Runs each task in this process as it is submitted (the default executor)."""

    def submit(self, fn: Callable, /, *args, **kwargs) -> cf.Future:
        future: cf.Future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as err:  # noqa: BLE001 - handed to the caller through the future (Ctrl-C is not)
            future.set_exception(err)
        return future


def execute(
    todo: list[Point],
    store: PointStore,
    batch_points: int,
    executor: cf.Executor,
    workers: int = 1,
    threads: int | None = None,
    on_point: Callable[[dict[str, Any]], None] | None = None,
) -> None:
    """Run ``todo`` batch by batch through ``executor`` (``workers`` task slots; two tasks per
    slot in flight, one for the in-process executor), writing each point to ``store`` as soon as
    all its parts are back. A task that raises marks its points failed with the error; the
    sweep goes on."""
    by_key = {p.key: p for p in todo}
    pending_parts = {p.key: 0 for p in todo}
    collected: dict[str, list[dict[str, Any]]] = {p.key: [] for p in todo}
    tasks = batches(todo, batch_points, workers)
    in_flight = 1 if isinstance(executor, InlineExecutor) else 2 * workers
    for task in tasks:
        for key, _, _ in task:
            pending_parts[key] += 1

    def finish(key: str, part: dict[str, Any]) -> None:
        collected[key].append(part)
        pending_parts[key] -= 1
        if pending_parts[key]:
            return
        point = by_key[key]
        record = store.record(point, collected.pop(key))
        store.write(record)
        if on_point is not None:
            on_point(record)

    def settle(future: cf.Future, task: list[Part]) -> None:
        try:
            parts = future.result()
        except Exception as err:  # noqa: BLE001 - a failing batch fails its points, not the sweep
            reason = f"{type(err).__name__}: {err}"
            parts = [
                {"key": key, "robots": robots, "runs": [], "error": reason, "seconds": 0.0} for key, _, robots in task
            ]
        for part in parts:
            finish(part["key"], part)

    flying: dict[cf.Future, list[Part]] = {}
    for task in tasks:
        flying[executor.submit(run_batch, task, threads)] = task
        while len(flying) >= in_flight:
            finished, _ = cf.wait(flying, return_when=cf.FIRST_COMPLETED)
            for future in finished:
                settle(future, flying.pop(future))
    for future in cf.as_completed(list(flying)):
        settle(future, flying.pop(future))
