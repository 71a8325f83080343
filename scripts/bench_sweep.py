"""Benchmark sweeps: runs per second of a 400-point sweep of 20 s simulations (1 ms physics,
100 Hz control) run serially, in lock-step batches in one process, and on Dask, against the
physics floor.

    python scripts/bench_sweep.py [--points 400] [--serial-points 40] [--repeats 3]

The sweep is configs/sweeps/mn_grid.yaml (m × n of the IT2 fixed controller on the parallel
robot) with the IT2 fixed controller alone, so that a point is one run. Modes:

- floor: serial single-threaded ``mj_step`` of the same number of steps (one MjData per run,
  20 000 steps each, no controller);
- physics of moving robots: the same steps in one single-threaded Batch driven by a sine
  torque, no controller (what the runs' physics alone costs once the robots move);
- serial: one point per ``simulate`` call, one physics thread (``--serial-points`` of them,
  scaled; a serial sweep's cost is linear in its points);
- batched, 1 thread / 2 threads: the whole sweep in one process, in lock-step batches of
  ``batch_points`` (mrrsim's in-process default), physics on 1 or 2 threads;
- Dask, 2 workers: a LocalCluster of two single-threaded worker processes (started outside the
  timing, as a running cluster would be).

Each mode's wall time is the median of ``--repeats``; "÷ floor" is its wall time over the
floor's for the same number of runs, "÷ physics" over the moving robots' physics; "× 1 process"
its throughput over batched, 1 thread.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
from mujoco.batch import Batch

from _timing import machine

from mrrsim.resources import configs_dir
from mrrsim.experiment.build import robot_model
from mrrsim.sweep.execute import InlineExecutor, execute
from mrrsim.sweep.points import points
from mrrsim.sweep.run import dask_executor, load_sweep
from mrrsim.sweep.store import PointStore


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=400)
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

    def moving(n: int) -> None:
        """The same steps in one single-threaded Batch under a 0.05 Hz sine torque, no controller:
        the physics of moving robots, which costs more than the floor's robots at rest."""
        batch = Batch(model, n, nthread=1, persistent=True)
        ctrl, substeps = batch.bind("ctrl"), round(config.sim.control_period / config.sim.physics_dt)
        for k in range(steps // substeps):
            ctrl[:] = 0.5 * np.sin(2 * np.pi * 0.05 * k * config.sim.control_period)
            batch.step(nstep=substeps)

    def sweep_with(executor, todo, workers: int, threads: int) -> None:
        with tempfile.TemporaryDirectory() as scratch:
            execute(todo, PointStore(Path(scratch)), sweep.batch_points, executor, workers, threads)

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
            timed("physics of moving robots (Batch, 1 thread, no controller)", lambda: moving(len(every)))
            timed(
                "serial (one point per simulate, 1 thread)",
                lambda: [sweep_with(InlineExecutor(), [p], 1, 1) for p in serial],
            )
            timed("batched, 1 process, 1 physics thread", lambda: sweep_with(InlineExecutor(), every, 1, 1))
            timed("batched, 1 process, 2 physics threads", lambda: sweep_with(InlineExecutor(), every, 1, 2))
            timed("Dask LocalCluster, 2 single-threaded workers", lambda: sweep_with(dask, every, slots, 1))

    median = {name: statistics.median(t) * (scale if name.startswith("serial") else 1.0) for name, t in timings.items()}
    floor_s = median["floor (serial mj_step, 1 thread)"]
    one = median["batched, 1 process, 1 physics thread"]
    physics = median["physics of moving robots (Batch, 1 thread, no controller)"]
    print(machine())
    print(
        f"{len(every)} points × {config.sim.duration:g} s ({steps} steps of {config.sim.physics_dt * 1e3:g} ms, "
        f"{round(config.sim.control_period / config.sim.physics_dt)} per control tick), medians of {args.repeats}"
    )
    print(f"serial: {len(serial)} points timed, scaled ×{scale:g}\n")
    print("| mode | wall (s) | runs/s | ÷ floor | ÷ physics | × 1 process |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name, wall in median.items():
        print(
            f"| {name} | {wall:.2f} | {len(every) / wall:.1f} | {wall / floor_s:.2f} | {wall / physics:.2f} | "
            f"{one / wall:.2f} |"
        )
    print("\ntargets: batched ÷ physics ≤ 1.1 and ÷ floor ≤ 1.5 (one process); Dask 2 workers × 1 process ≥ 1.6")


if __name__ == "__main__":
    with contextlib.suppress(KeyboardInterrupt):
        main()
