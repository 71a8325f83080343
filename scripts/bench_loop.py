"""Benchmark the closed loop: the paper suite against the physics, per-tick controller latency for
two joints, and the kernels' first-call compile time.

    python scripts/bench_loop.py [--repeats 7] [--duration 60]

1. The paper suite (configs/paper_handtuned.yaml: 2 configurations × 5 controllers, 1 ms physics,
   100 Hz control), recording off, against
   - the suite recording every channel at the control rate, as ``mrrsim run`` does
     by default (one MCAP and one Rerun .rrd per run, link poses every tick), into a temporary
     directory;
   - the physics floor: the same simulations stepped the same number of steps with no controller,
     the way the suite steps them (both configurations, which share one structure, in one
     mujoco.batch.Batch with a model per simulation, same threads, 10 substeps per tick; with
     the paper's model-based rate observer, a second simulation per run for its model copy);
   - the same Batch replaying the suite's applied torques open loop: the physics of the moving
     robots alone, which costs more than the floor's, where nothing moves under control;
   - serial single-threaded mj_step of the runs' plants;
   - Batch.step's own wall inside the suite, recording off and on: whether the recording takes
     the physics threads' time.
2. One controller tick for two joints (TrackingController.step on a (2,) angle vector): each
   controller of the suite, the IT2 fixed controller with every type-reducing engine; the IT2
   controllers without and with the compensator u_e for two and three joints, interleaved; then
   TSK5 and KM inside the loop (the parallel robot simulated with that one controller).
3. The baselines on the thesis's plant (configs/baselines.yaml), one type at a time, five copies on
   both robots (ten runs, the paper suite's batch):
   the loop's wall, the time its model terms took in MuJoCo (mrrsim.sim.model_terms: the Batch's
   forward and the copies in and out), the wall less that time, and each ÷ the same runs' physics
   replayed open loop; PD beside them. Target: the wall less the model terms ≤ 1.10 × the replay.
4. The kernels' first call in a fresh process: with an empty numba cache (the compile,
   as in a fresh clone) and with the cache that run left (the load).
Medians over repeats; the suites, the recorded suite, the floor and the replay are interleaved in
each repeat, and each ratio is the median of the per-repeat ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import mujoco
from mujoco.batch import Batch

from _replay import open_loop
from _timing import machine, median_time

from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.experiment.recording import SuiteRecorder
from mrrsim.experiment.build import control_law, observer_gains, reference, robot_model
from mrrsim.control import CompensatorConfig, TrackingController
from mrrsim.control.model_terms import needs_of
from mrrsim.resources import configs_dir
from mrrsim.sim import loop
from mrrsim.sim.model_terms import ModelTerms

ENGINES = ("km", "ekm", "eiasc", "wu_mendel")
#: Copies of each baseline in section 3: as many runs as the paper suite's.
COPIES = 5

#: Run in a fresh process: the first reset-and-step of a controller for each kernel, and a short
#: suite for the loop's own kernels; seconds per line.
FIRST_CALLS = """
import time
t0 = time.perf_counter()
from mrrsim.config import load_experiment
from mrrsim.control import TrackingController
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import control_law, reference
from mrrsim.resources import configs_dir
config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=0.05"])
ref = reference(config.reference, 2)
print(f"imports (mrrsim, numba) {time.perf_counter() - t0:.3f}")
it2 = next(c for c in config.controllers if c.name == "IT2 varying")
fixed = next(c for c in config.controllers if c.name == "IT2 fixed")
for label, cfg in (("PD", config.controllers[0]), ("fuzzy-PD, linear engines", it2),
                   ("fuzzy-PD, type-reducing engines", fixed.model_copy(update={"engine": "km"}))):
    start = time.perf_counter()
    controller = TrackingController(control_law(cfg, config, 2), ref, 0.01)
    controller.reset(ref(0.0)[0])
    controller.step(0.01, ref(0.0)[0])
    print(f"{label} {time.perf_counter() - start:.3f}")
start = time.perf_counter()
run_suite(config, progress=False)
print(f"the loop's bookkeeping (a 0.05 s suite) {time.perf_counter() - start:.3f}")
"""


def controller_ticks(law, ref, settings, n: int):
    """A function that resets a TrackingController with ``law`` and steps it ``n`` ticks at a fixed angle."""
    controller = TrackingController(law, ref, settings.control_period)
    q = ref(0.0)[0] + 0.01

    def ticks() -> None:
        controller.reset(q)
        for k in range(n):
            controller.step(k * settings.control_period, q)

    return ticks


def physics_inside(fn: Callable[[], None]) -> tuple[float, float]:
    """(wall of ``fn``, the time it spent in ``Batch.step``), s: the loop's Batch timed per call."""
    spent = [0.0]

    class TimedBatch(Batch):
        def step(self, *args, **kwargs):
            start = time.perf_counter()
            super().step(*args, **kwargs)
            spent[0] += time.perf_counter() - start

    original, loop.Batch = loop.Batch, TimedBatch
    try:
        start = time.perf_counter()
        fn()
        return time.perf_counter() - start, spent[0]
    finally:
        loop.Batch = original


def model_term_costs(repeats: int, duration: float) -> None:
    """Section 3: per baseline type, the loop's wall, its model terms' MuJoCo time, and both ÷ the replay."""
    spent = [0.0]
    original = ModelTerms.__call__

    def timed_terms(self, q, qd):
        start = time.perf_counter()
        original(self, q, qd)
        spent[0] += time.perf_counter() - start

    base = load_experiment(configs_dir() / "baselines.yaml", [f"sim.duration={duration}"])
    print(f"\nthe baselines on the thesis's plant (configs/baselines.yaml), one type × {COPIES} on both robots, {duration:g} s, "
          f"{base.sim.control_period * 1e3:g} ms control (medians of {repeats} interleaved repeats, spread min-max)")  # fmt: skip
    print(f"{'controller':<10} {'terms':<22} {'wall (s)':>8} {'terms (s)':>9} {'÷ replay':>17} {'less terms ÷ replay':>20}")
    ModelTerms.__call__ = timed_terms
    try:
        for cfg in (c for c in base.controllers if c.name == "PD" or c.type not in ("pd", "fuzzy_fixed", "fuzzy_varying")):
            copies = [cfg.model_copy(update={"name": f"{cfg.name} {k}"}) for k in range(COPIES)]
            only = base.model_copy(update={"controllers": copies, "baseline": copies[0].name})
            traces = [r.trace for r in run_suite(only, progress=False)]
            plants = [robot_model(r) for r in only.robots for _ in copies]  # in the results' order
            replay = open_loop(plants, traces, [], only.sim, only.sim.threads)
            rows = []
            for _ in range(repeats):
                spent[0] = 0.0
                wall = median_time(lambda: run_suite(only, progress=False), 1)
                rows.append((wall, spent[0], median_time(replay, 1)))
            wall, terms = statistics.median(r[0] for r in rows), statistics.median(r[1] for r in rows)
            ratio = [r[0] / r[2] for r in rows]
            less = [(r[0] - r[1]) / r[2] for r in rows]
            spread = lambda v: f"{statistics.median(v):.2f} ({min(v):.2f}-{max(v):.2f})"  # noqa: E731
            needs = ", ".join(sorted(needs_of(cfg))) or "none"
            print(f"{cfg.name:<10} {needs:<22} {wall:8.2f} {terms:9.2f} {spread(ratio):>17} {spread(less):>20}")
    finally:
        ModelTerms.__call__ = original


def first_calls() -> list[tuple[str, float, float]]:
    """(what, cold s, cached s): FIRST_CALLS in a fresh process with an empty numba cache, then again."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        runs = [
            subprocess.run([sys.executable, "-c", FIRST_CALLS], env=env, check=True, capture_output=True, text=True)
            for _ in range(2)
        ]
    lines = [[line.rsplit(" ", 1) for line in r.stdout.strip().splitlines()] for r in runs]
    return [(what, float(cold), float(warm)) for (what, cold), (_, warm) in zip(*lines)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--ticks", type=int, default=3000, help="controller ticks per latency repeat")
    parser.add_argument("--only-baselines", action="store_true", help="section 3 alone")
    args = parser.parse_args()
    if args.only_baselines:
        print(machine())
        model_term_costs(args.repeats, args.duration)
        return

    config = load_experiment(configs_dir() / "paper_handtuned.yaml", [f"sim.duration={args.duration}"])
    settings = config.sim
    models = [robot_model(r) for r in config.robots]
    n_runs = len(config.controllers)
    steps = settings.n_ticks * settings.substeps
    # The loop's Batch: a simulation per run and, with a model-based rate observer, one more per
    # run for the observer's model copy (mrrsim.sim.observer), stepped with it every tick.
    observed = observer_gains(config) is not None
    plants = [m for m in models for _ in range(n_runs)]
    simulations = plants + (plants if observed else [])

    def suite() -> None:
        run_suite(config, progress=False)

    def recorded() -> None:
        with tempfile.TemporaryDirectory() as directory:
            recorder = SuiteRecorder(Path(directory), config)
            run_suite(config, progress=False, on_block=recorder, block_ticks=config.record.block_ticks)
            recorder.close(complete=True)

    def floor():
        # As the suite steps them: robots of one structure in one Batch, one model per simulation.
        batch = Batch(models[0], len(simulations), nthread=settings.threads, persistent=True)
        batch.set_models(simulations)
        for _ in range(settings.n_ticks):
            batch.step(nstep=settings.substeps)

    traces = [r.trace for r in run_suite(config, progress=False)]
    replay = open_loop(plants, traces, range(len(traces)) if observed else [], settings, settings.threads)

    def serial():
        for model in models:
            for _ in range(n_runs):
                data = mujoco.MjData(model)
                for _ in range(steps):
                    mujoco.mj_step(model, data)

    print(machine())
    print(
        f"paper suite: {len(models)} configurations × {n_runs} controllers × {args.duration:g} s, "
        f"{settings.physics_dt * 1e3:g} ms physics, {1 / settings.control_period:g} Hz control, "
        f"{len(simulations)} simulations a step ({'with' if observed else 'no'} observer copies), "
        f"{settings.threads or os.cpu_count()} physics threads; medians of {args.repeats} interleaved repeats, "
        "spread min-max\n"
    )
    # Interleaved, so that each repeat's ratios compare runs made moments apart on a shared machine.
    timed = {"suite": suite, "recorded": recorded, "floor": floor, "replay": replay}
    walls: dict[str, list[float]] = {name: [] for name in timed}
    for _ in range(args.repeats):
        for name, fn in timed.items():
            walls[name].append(median_time(fn, 1))
    t_serial = median_time(serial, max(1, args.repeats // 2))
    med = {k: statistics.median(v) for k, v in walls.items()}

    def over(a: str, b: str) -> tuple[float, float, float]:
        ratios = [x / y for x, y in zip(walls[a], walls[b])]
        return statistics.median(ratios), min(ratios), max(ratios)

    def cell(ratio: tuple[float, float, float]) -> str:
        return f"{ratio[0]:.2f} ({ratio[1]:.2f}-{ratio[2]:.2f})"

    print(f"{'what':<44} {'wall (s)':>17} {'÷ replay':>17} {'÷ floor':>17}")
    rows = [
        ("paper suite, recording off", "suite", "target ÷ replay <= 1.05"),
        ("paper suite, recording on", "recorded", f"recorded / off = {cell(over('recorded', 'suite'))}, target <= 1.3"),
        ("physics replay (suite torques, open loop)", "replay", ""),
        ("physics floor (same Batch, no controller)", "floor", ""),
    ]
    for label, key, note in rows:
        wall = f"{med[key]:.2f} ({min(walls[key]):.2f}-{max(walls[key]):.2f})"
        print(f"{label:<44} {wall:>17} {cell(over(key, 'replay')):>17} {cell(over(key, 'floor')):>17}   {note}")
    print(f"{'serial single-threaded mj_step':<44} {t_serial:17.2f}")

    # Whether the recording takes the physics threads' time: Batch.step's own wall inside the loop.
    print(f"\nthe physics inside the loop: Batch.step's wall, s (median of {args.repeats})")
    print(f"{'what':<28} {'loop wall':>10} {'Batch.step':>11} {'the rest':>9}")
    for label, fn in (("recording off", suite), ("recording on", recorded)):
        walls_in = [physics_inside(fn) for _ in range(args.repeats)]
        total, physics = (statistics.median(w[i] for w in walls_in) for i in (0, 1))
        print(f"{label:<28} {total:10.2f} {physics:11.2f} {total - physics:9.2f}")

    print(f"\nper-tick controller latency, two joints (median of {args.repeats} × {args.ticks} ticks)")
    print(f"{'controller':<28} {'tick (µs)':>10}  target")
    it2 = next(c for c in config.controllers if c.name == "IT2 fixed")
    targets = {"PD": "<= 2", "IT2 varying": "<= 5", "IT2 fixed": "<= 5", "IT2 fixed, engine km": "<= 15"}
    rows = [(c.name, c) for c in config.controllers]
    rows += [(f"IT2 fixed, engine {e}", it2.model_copy(update={"engine": e})) for e in ENGINES]
    ref2 = reference(config.reference, 2)
    for label, cfg in rows:
        tick = median_time(controller_ticks(control_law(cfg, config, 2), ref2, settings, args.ticks), args.repeats)
        print(f"{label:<28} {tick / args.ticks * 1e6:10.2f}  {targets.get(label, '')}")

    print(f"\nthe compensator u_e: each controller without and with it, interleaved (medians of {args.repeats})")
    print(f"{'controller':<14} {'joints':>6} {'without (µs)':>13} {'with u_e (µs)':>14} {'with / without':>15}")
    varying = next(c for c in config.controllers if c.name == "IT2 varying")
    for n_joints in (2, 3):  # u_e's basis: 8 × 3 features for two joints, 64 × 6 for three
        ref = reference(config.reference, n_joints)
        for label, cfg in (
            ("IT2 fixed", it2),
            ("IT2 varying", varying.model_copy(update={"lambda_": [1.0, 1.9, 1.9][:n_joints]})),
        ):
            pair = [
                controller_ticks(control_law(c, config, n_joints), ref, settings, args.ticks)
                for c in (cfg, cfg.model_copy(update={"compensator": CompensatorConfig()}))
            ]
            walls_pair = [[median_time(fn, 1) for fn in pair] for _ in range(args.repeats)]
            plain, with_ue = (statistics.median(w[i] for w in walls_pair) / args.ticks * 1e6 for i in (0, 1))
            ratio = statistics.median(w[1] / w[0] for w in walls_pair)
            print(f"{label:<14} {n_joints:>6} {plain:13.2f} {with_ue:14.2f} {ratio:15.2f}")

    print("\ninside the loop: the parallel robot with only the IT2 fixed controller, per control tick")
    print(f"{'engine':<10} {'tick (µs)':>10}")
    for engine in ("tsk5", "km"):
        only = load_experiment(
            configs_dir() / "paper_handtuned.yaml",
            [
                f"sim.duration={args.duration}",
                "robots=[parallel]",
                "baseline=IT2 fixed",
                f"controllers=[{{name: IT2 fixed, type: fuzzy_fixed, sets: it2, engine: {engine}}}]",
            ],
        )
        wall = median_time(lambda: run_suite(only, progress=False), args.repeats)
        print(f"{engine:<10} {wall / settings.n_ticks * 1e6:10.1f}")

    model_term_costs(args.repeats, args.duration)

    print("\nfirst call in a fresh process (s): an empty numba cache (the compile), then the cache it left (the load)")
    print(f"{'what':<44} {'cold':>7} {'cached':>7}")
    for what, cold, warm in first_calls():
        print(f"{what:<44} {cold:7.2f} {warm:7.2f}")


if __name__ == "__main__":
    main()
