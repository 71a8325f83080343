"""Benchmark the closed loop: the paper suite against the bare physics floor, and per-tick
controller latency for two joints.

    python scripts/bench_loop.py [--repeats 3] [--duration 60]

1. The paper suite (configs/paper.yaml: 2 configurations × 5 controllers, 1 ms physics,
   100 Hz control), recording off, against
   - the same suite recording every channel at the control rate, as ``mrrsim run`` does by
     default (one MCAP and one Rerun .rrd per run, link poses every tick), into a temporary
     directory;
   - the physics floor: the same models stepped the same number of steps with no controller,
     the way the suite steps them (both configurations, which share one structure, in one
     mujoco.batch.Batch with a model per run, same threads, 10 substeps per tick);
   - the same Batch replaying the suite's applied torques open loop: the physics of the moving
     robots alone, which costs more than the floor's, where nothing moves under control;
   - serial single-threaded mj_step of the same runs.
2. One controller tick for two joints (TrackingController.step on a (2,) angle vector): each
   controller of the suite, the IT2 fixed controller with TSK5 against exact KM; the IT2
   controllers without and with the compensator u_e for two and three joints, interleaved; then
   TSK5 and KM inside the loop (the parallel robot simulated with that one controller).
Medians over repeats; the suite, the recorded suite, the floor and the replay are interleaved in
each repeat, and each ratio is the median of the per-repeat ratios.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import tempfile
from pathlib import Path

import mujoco
import numpy as np
from mujoco.batch import Batch

from _timing import median_time

from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.experiment.recording import SuiteRecorder
from mrrsim.experiment.build import control_law, reference, robot_description
from mrrsim.control import CompensatorConfig, TrackingController
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout, build


def controller_ticks(law, ref, settings, n: int):
    """A function that resets a TrackingController with ``law`` and steps it ``n`` ticks at a fixed angle."""
    controller = TrackingController(law, ref, settings.control_period)
    q = ref(0.0)[0] + 0.01

    def ticks() -> None:
        controller.reset(q)
        for k in range(n):
            controller.step(k * settings.control_period, q)

    return ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--ticks", type=int, default=3000, help="controller ticks per latency repeat")
    args = parser.parse_args()

    config = load_experiment(configs_dir() / "paper.yaml", [f"sim.duration={args.duration}"])
    settings = config.sim
    models = [build(robot_description(r))[0] for r in config.robots]
    n_runs = len(config.controllers)
    steps = settings.n_ticks * settings.substeps

    def suite():
        run_suite(config, progress=False)

    def recorded():
        with tempfile.TemporaryDirectory() as directory:
            recorder = SuiteRecorder(Path(directory), config)
            run_suite(config, progress=False, on_block=recorder, block_ticks=config.record.block_ticks)
            recorder.close(complete=True)

    def floor():
        # As the suite steps them: robots of one structure in one Batch, one model per run.
        batch = Batch(models[0], len(models) * n_runs, nthread=config.sim.threads, persistent=True)
        batch.set_models([m for m in models for _ in range(n_runs)])
        for _ in range(settings.n_ticks):
            batch.step(nstep=settings.substeps)

    traces = [r.trace for r in run_suite(config, progress=False)]
    robot = RobotReadout.from_model(models[0])

    def replay():
        # The same steps with the suite's applied torques played back open loop: the physics of
        # the moving robots, without any controller or loop bookkeeping.
        batch = Batch(models[0], len(traces), nthread=config.sim.threads, persistent=True)
        batch.set_models([m for m in models for _ in range(n_runs)])
        qpos, qvel, ctrl = batch.bind("qpos"), batch.bind("qvel"), batch.bind("ctrl")
        qpos[:, robot.qpos_adr] = np.stack([tr.q[0] for tr in traces])
        qvel[:, robot.dof_adr] = np.stack([tr.qd[0] for tr in traces])
        batch.forward()
        commands = np.stack([tr.tau / robot.gear for tr in traces], axis=1)
        for k in range(settings.n_ticks):
            ctrl[:, robot.actuator_ids] = commands[k]
            batch.step(nstep=settings.substeps)

    def serial():
        for model in models:
            for _ in range(n_runs):
                data = mujoco.MjData(model)
                for _ in range(steps):
                    mujoco.mj_step(model, data)

    print(
        f"mujoco {mujoco.__version__}, numpy {np.__version__}, Python {platform.python_version()}, {platform.machine()}"
    )
    print(
        f"paper suite: {len(models)} configurations × {n_runs} controllers × {args.duration:g} s, "
        f"{settings.physics_dt * 1e3:g} ms physics, {1 / settings.control_period:g} Hz control; medians of {args.repeats}\n"
    )
    # Interleaved, so that each repeat's ratios compare runs made moments apart on a shared machine.
    walls: dict[str, list[float]] = {"suite": [], "recorded": [], "floor": [], "replay": []}
    for _ in range(args.repeats):
        for name, fn in (("suite", suite), ("recorded", recorded), ("floor", floor), ("replay", replay)):
            walls[name].append(median_time(fn, 1))
    t_serial = median_time(serial, max(1, args.repeats // 2))
    med = {k: statistics.median(v) for k, v in walls.items()}
    ratio = {k: statistics.median(s / o for s, o in zip(walls["suite"], v)) for k, v in walls.items()}
    print(f"{'what':<44} {'wall (s)':>9} {'suite / this':>13}")
    print(f"{'paper suite (mrrsim run, recording off)':<44} {med['suite']:9.2f} {1.0:13.2f}")
    recorded_ratio = statistics.median(r / s for r, s in zip(walls["recorded"], walls["suite"]))
    print(
        f"{'paper suite, recording on (MCAP + .rrd)':<44} {med['recorded']:9.2f} {1 / recorded_ratio:13.2f}"
        f"   recorded / off = {recorded_ratio:.2f}, target <= 2"
    )
    print(f"{'physics floor (same Batch, no controller)':<44} {med['floor']:9.2f} {ratio['floor']:13.2f}   target <= 2")
    print(f"{'physics replay (suite torques, open loop)':<44} {med['replay']:9.2f} {ratio['replay']:13.2f}")
    print(f"{'serial single-threaded mj_step':<44} {t_serial:9.2f} {med['suite'] / t_serial:13.2f}")

    print(f"\nper-tick controller latency, two joints (median of {args.repeats} × {args.ticks} ticks)")
    print(f"{'controller':<28} {'µs / tick':>10}")
    rows = [(c.name, c) for c in config.controllers]
    it2 = next(c for c in config.controllers if c.name == "IT2 fixed")
    rows += [("IT2 fixed, engine tsk5", it2), ("IT2 fixed, engine km", it2.model_copy(update={"engine": "km"}))]
    for label, cfg in rows:
        ticks = controller_ticks(control_law(cfg, config, 2), reference(config.reference, 2), settings, args.ticks)
        print(f"{label:<28} {median_time(ticks, args.repeats) / args.ticks * 1e6:10.1f}")

    print(f"\nthe compensator u_e: the same controller without and with it, interleaved (medians of {args.repeats})")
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
            walls = [[median_time(fn, 1) for fn in pair] for _ in range(args.repeats)]
            plain, with_ue = (statistics.median(w[i] for w in walls) / args.ticks * 1e6 for i in (0, 1))
            ratio = statistics.median(w[1] / w[0] for w in walls)
            print(f"{label:<14} {n_joints:>6} {plain:13.1f} {with_ue:14.1f} {ratio:15.2f}")

    print("\ninside the loop: the parallel robot with only the IT2 fixed controller, per control tick")
    print(f"{'engine':<28} {'µs / tick':>10}")
    for engine in ("tsk5", "km"):
        only = load_experiment(
            configs_dir() / "paper.yaml",
            [
                f"sim.duration={args.duration}",
                "robots=[parallel]",
                "baseline=IT2 fixed",
                f"controllers=[{{name: IT2 fixed, type: fuzzy_fixed, sets: it2, engine: {engine}}}]",
            ],
        )
        wall = median_time(lambda: run_suite(only, progress=False), args.repeats)
        print(f"{engine:<28} {wall / settings.n_ticks * 1e6:10.1f}")


if __name__ == "__main__":
    main()
