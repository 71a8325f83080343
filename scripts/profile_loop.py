"""Where a control tick's Python goes: each part of the loop timed per call, in µs per tick.

    python scripts/profile_loop.py [--duration 60]

The paper suite, recording off, with the loop's parts (mrrsim.sim) and the controller's step
wrapped in a timer each (which adds about half a microsecond a call of its own); one run first
to load the kernels. Nested parts are inside their callers' figures (the controllers' call
inside the groups' step, which is inside the control tick).
"""

from __future__ import annotations

import argparse
import collections
import time

from mrrsim.config import load_experiment
from mrrsim.control import tracking
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir
from mrrsim.sim import actuator, buffers, events, groups, health, loop, observer, sensors

PARTS = [
    (loop._Loop, "control"),
    (loop._Loop, "advance"),
    (groups.ControllerGroups, "step"),
    (tracking.TrackingController, "step"),
    (sensors.RowEncoders, "__call__"),
    (observer.RateObserver, "correct"),
    (observer.RateObserver, "predict"),
    (buffers.TraceBuffers, "group_tick"),
    (buffers.TraceBuffers, "plant_slots"),
    (buffers.TraceBuffers, "disturbance_tick"),
    (actuator.Actuator, "slot"),
    (actuator.Actuator, "apply_recorded"),
    (health.HealthCheck, "unhealthy"),
    (events.PlantEvents, "advance"),
    (events.PlantEvents, "apply"),
    (buffers.BlockStream, "recorded"),
    (buffers.BlockStream, "hand_on_if_full"),
]


def timed(spent: collections.Counter, cls, name: str) -> None:
    """Replace ``cls.name`` by a wrapper adding its wall time to ``spent``."""
    method, label = getattr(cls, name), f"{cls.__name__}.{name}"

    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return method(*args, **kwargs)
        finally:
            spent[label] += time.perf_counter() - start

    setattr(cls, name, wrapper)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    args = parser.parse_args()
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", [f"sim.duration={args.duration}"])
    spent: collections.Counter = collections.Counter()
    for cls, name in PARTS:
        timed(spent, cls, name)
    run_suite(config, progress=False)
    spent.clear()
    start = time.perf_counter()
    run_suite(config, progress=False)
    wall, ticks = time.perf_counter() - start, config.sim.n_ticks
    print(f"paper suite, recording off: {wall:.2f} s, {wall / ticks * 1e6:.1f} µs a control tick")
    print(f"{'part':<36} {'µs/tick':>8} {'s':>7}")
    for label, seconds in spent.most_common():
        print(f"{label:<36} {seconds / ticks * 1e6:8.1f} {seconds:7.3f}")


if __name__ == "__main__":
    main()
