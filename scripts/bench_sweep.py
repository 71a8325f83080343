"""Benchmark sweeps: runs per second of a 100-point sweep of 20 s simulations (1 ms physics,
100 Hz control) run serially, in lock-step batches in one process, and on Dask, against the
physics floor.

    python scripts/bench_sweep.py [--points 100] [--serial-points 40] [--repeats 3]

The sweep is configs/sweeps/mn_grid.yaml (m × n of the IT2 fixed controller on the parallel
robot) with the IT2 fixed controller alone, so that a point is one run. Modes:

- floor: serial single-threaded ``mj_step`` of the same number of steps (one MjData per run,
  20 000 steps each, no controller);
- physics replay: the batched sweep's runs (simulated once beforehand, their traces kept)
  replayed open loop in one single-threaded Batch per batch, with their applied torques and, for
  a model-based rate observer (the paper's), its model copies (``_replay.open_loop``): the
  physics of the robots moving as they did, with no controller; on 2 threads too, the
  machine's own ceiling for two workers;
- serial: one point per ``simulate`` call, one physics thread (``--serial-points`` of them,
  scaled; a serial sweep's cost is linear in its points);
- batched, 1 thread / 2 threads: the whole sweep in one process, in lock-step batches of
  ``batch_points`` (mrrsim's in-process default), physics on 1 or 2 threads;
- Dask, 2 workers: a LocalCluster of two single-threaded worker processes (started outside the
  timing, as a running cluster would be).

Each mode's wall time is the median of ``--repeats``, the modes interleaved in each repeat;
"÷ floor" is its wall time over the floor's for the same number of runs, "÷ physics" over the
physics replay's, "× 1 process" its throughput over batched, 1 thread: each the median (and
min-max) of the ratios within a repeat.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import tempfile
import time
from pathlib import Path
from typing import Callable

import mujoco

from _replay import open_loop
from _timing import machine

from mrrsim.resources import configs_dir
from mrrsim.experiment.build import robot_model
from mrrsim.sweep import execute as execute_module
from mrrsim.sweep.execute import InlineExecutor, execute
from mrrsim.sweep.points import points
from mrrsim.sweep.run import dask_executor, load_sweep
from mrrsim.sweep.store import PointStore


PHYSICS = "physics replay (Batch, 1 thread, no controller)"
PHYSICS_2 = "physics replay (Batch, 2 threads, no controller)"


def replayed(sweep_once: Callable[[], None]) -> dict[int, Callable[[], None]]:
    """Run the batched sweep once (``sweep_once``), keeping each batch's traces whole, and return
    the replay of its physics on 1 and on 2 threads: every batch's runs, with their observer
    copies, open loop (``_replay.open_loop``)."""
    kept: dict[int, list[Callable[[], None]]] = {1: [], 2: []}
    simulate = execute_module.simulate

    def keeping(models, runs, settings, threads, **kwargs):
        traces = simulate(models, runs, settings, threads, **{**kwargs, "keep_every": 1})
        observed = [i for i, run in enumerate(runs) if run.observer_gains is not None]
        for n, replays in kept.items():
            replays.append(open_loop(models, traces, observed, settings, n))
        return traces

    execute_module.simulate = keeping
    try:
        sweep_once()
    finally:
        execute_module.simulate = simulate
    return {n: lambda replays=replays: [replay() for replay in replays] for n, replays in kept.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100)
    parser.add_argument("--serial-points", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    path = configs_dir() / "sweeps" / "mn_grid.yaml"
    side = round(args.points**0.5)
    overrides = [
        "set.controllers=[{name: IT2 fixed, type: fuzzy_fixed, sets: it2}]",
        "set.baseline=IT2 fixed",
        f"axes.0.linspace.num={side}",
        f"axes.1.linspace.num={args.points // side}",
    ]
    sweep = load_sweep(path, overrides)
    every = points(sweep, path.parent)
    config = every[0].config
    steps = round(config.sim.duration / config.sim.physics_dt)
    model = robot_model(config.robots[0])
    model.opt.timestep = config.sim.physics_dt

    def floor(n: int) -> None:
        for _ in range(n):
            mujoco.mj_step(model, mujoco.MjData(model), nstep=steps)

    def sweep_with(executor, todo, workers: int, threads: int) -> None:
        with tempfile.TemporaryDirectory() as scratch:
            execute(todo, PointStore(Path(scratch)), sweep.batch_points, executor, workers, threads)

    replays = replayed(lambda: sweep_with(InlineExecutor(), every, 1, 1))
    timings: dict[str, list[float]] = {}

    def timed(name: str, fn) -> None:
        start = time.perf_counter()
        fn()
        timings.setdefault(name, []).append(time.perf_counter() - start)

    serial = every[: args.serial_points]
    scale = len(every) / len(serial)
    with tempfile.TemporaryDirectory() as scratch, dask_executor(2, None, Path(scratch)) as (dask, slots):
        sweep_with(dask, every[:4], slots, 1)  # warm the workers: imports and the model cache
        for _ in range(args.repeats):
            timed("floor (serial mj_step, 1 thread)", lambda: floor(len(every)))
            timed(PHYSICS, replays[1])
            timed(PHYSICS_2, replays[2])
            timed(
                "serial (one point per simulate, 1 thread)",
                lambda: [sweep_with(InlineExecutor(), [p], 1, 1) for p in serial],
            )
            timed("batched, 1 process, 1 physics thread", lambda: sweep_with(InlineExecutor(), every, 1, 1))
            timed("batched, 1 process, 2 physics threads", lambda: sweep_with(InlineExecutor(), every, 1, 2))
            timed("Dask LocalCluster, 2 single-threaded workers", lambda: sweep_with(dask, every, slots, 1))

    for name in timings:
        if name.startswith("serial"):
            timings[name] = [t * scale for t in timings[name]]
    floor_name, one_name = "floor (serial mj_step, 1 thread)", "batched, 1 process, 1 physics thread"

    def ratio(a: str, b: str, invert: bool = False) -> str:
        """The median and min-max of the per-repeat ratios a / b (b / a if ``invert``)."""
        pairs = [(y / x if invert else x / y) for x, y in zip(timings[a], timings[b])]
        return f"{statistics.median(pairs):.2f} ({min(pairs):.2f}-{max(pairs):.2f})"

    print(machine())
    print(
        f"{len(every)} points × {config.sim.duration:g} s ({steps} steps of {config.sim.physics_dt * 1e3:g} ms, "
        f"{round(config.sim.control_period / config.sim.physics_dt)} per control tick), medians of {args.repeats} "
        "interleaved repeats; the ratios are medians of per-repeat ratios (min-max)"
    )
    print(f"serial: {len(serial)} points timed, scaled ×{scale:g}\n")
    print("| mode | wall (s) | runs/s | ÷ floor | ÷ physics | × 1 process |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, walls in timings.items():
        wall = statistics.median(walls)
        print(
            f"| {name} | {wall:.2f} | {len(every) / wall:.1f} | {ratio(name, floor_name)} | {ratio(name, PHYSICS)} | "
            f"{ratio(name, one_name, invert=True)} |"
        )
    print("\ntargets: batched ÷ physics ≤ 1.05 (one process, 1 thread); Dask 2 workers × 1 process ≥ 1.8")


if __name__ == "__main__":
    with contextlib.suppress(KeyboardInterrupt):
        main()
