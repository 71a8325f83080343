"""Benchmark a user's control law, which runs as NumPy, against mrrsim's compiled kernels: the
per-tick cost of one TrackingController.step for two joints.

    python scripts/bench_user_law.py [--repeats 7] [--ticks 2000]

Laws, each built from examples/plugins/pid.yaml's entries (loaded through its plugins: entry):
PD (a kernel), the plugin's PID (NumPy: reset and __call__), IT2 fixed (a kernel); each for one run
(rows = 1, a (2,) angle vector) and for a tracking group of 100 runs (rows = 100), as a sweep batches
them. Medians over repeats of ``ticks`` steps, the laws interleaved in each repeat; the ratio is
the median of the per-repeat ratios to PD's.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from _timing import machine

from mrrsim.config import load_experiment
from mrrsim.control import TrackingController
from mrrsim.control.registry import controller_type
from mrrsim.experiment.build import controller_row, reference, sensing

CONFIG = Path(__file__).resolve().parent.parent / "examples" / "plugins" / "pid.yaml"
LAWS = ("PD", "PID", "IT2 fixed")


def _controller(config, name: str, rows: int) -> tuple[TrackingController, np.ndarray]:
    """The entry ``name`` built for ``rows`` runs (one law over all of them, as a tracking group stacks
    them), reset at rest; a single run takes a (2,) angle vector, as on a robot."""
    entry = next(c for c in config.controllers if c.name == name)
    law = controller_type(entry.type).build([controller_row(config, entry, 2)] * rows, 2)
    controller = TrackingController(
        law, reference(config.reference, 2), config.sim.control_period, sensing(config).rate
    )
    q = np.zeros(2) if rows == 1 else np.zeros((rows, 2))
    controller.reset(q)
    return controller, q


def _per_tick(controller: TrackingController, q: np.ndarray, ticks: int, period: float) -> float:
    start = time.perf_counter()
    for k in range(ticks):
        controller.step(k * period, q)
    return (time.perf_counter() - start) / ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--ticks", type=int, default=2000)
    args = parser.parse_args()
    config = load_experiment(CONFIG)
    period = config.sim.control_period
    print(machine())
    print(f"one TrackingController.step, 2 joints; medians of {args.repeats} repeats of {args.ticks} ticks\n")
    print("| law | runs | how it runs | per tick (µs) | × PD |")
    print("| --- | ---: | --- | ---: | ---: |")
    for rows in (1, 100):
        made = {name: _controller(config, name, rows) for name in LAWS}
        for controller, q in made.values():
            _per_tick(controller, q, 50, period)  # compiled, warmed
        times: dict[str, list[float]] = {name: [] for name in LAWS}
        for _ in range(args.repeats):
            for name, (controller, q) in made.items():
                times[name].append(_per_tick(controller, q, args.ticks, period))
        for name in LAWS:
            ratio = statistics.median(t / p for t, p in zip(times[name], times["PD"]))
            how = "NumPy (a plugin's law)" if name == "PID" else "compiled kernel"
            print(f"| {name} | {rows} | {how} | {statistics.median(times[name]) * 1e6:.1f} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
