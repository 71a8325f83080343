"""Benchmark: a tuning study's wall time against a batched sweep of the same runs (issue 16's
target: at most 1.1x, so that the study's own cost is small next to the simulation: Optuna's asks
and tells in its journal, validating and scoring the candidates, the smaller first batch, the
held-out table and the figures).

The study is configs/tune/paper.yaml (five controllers, their spaces, CMA-ES, two training seeds)
with its 60 s runs (--duration) and a smaller budget (--budget; the default 21 is the hand-tuned
start and two generations of 10), held out on one condition. The sweep is every experiment the
study simulated (the baseline's and every candidate's training runs, the held-out runs), rebuilt
from the stored trials, through the same sweep executor and batch size in one call. Both run in
this process, one after the other, in fresh directories; the table gives each repeat and the
medians, and the median of the per-repeat ratios.

    python scripts/bench_tune.py [--repeats 3] [--duration 60] [--budget 21]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import yaml
from _timing import machine

from mrrsim.resources import configs_dir
from mrrsim.sweep.execute import InlineExecutor, execute
from mrrsim.sweep.store import PointStore
from mrrsim.tune import load_tune, run_tune
from mrrsim.tune.engine import Setup
from mrrsim.tune.study import JOURNAL, storage


def _config(directory: Path, duration: float, budget: int) -> Path:
    document = yaml.safe_load((configs_dir() / "tune" / "paper.yaml").read_text())
    document["base"] = str(configs_dir() / "paper_handtuned.yaml")
    document["set"] = {**document.get("set", {}), "sim.duration": duration}
    document["budget"] = budget
    document["held_out"] = {"seeds": [101, 102], "conditions": [document["held_out"]["conditions"][0]]}
    path = directory / "tune.yaml"
    path.write_text(yaml.safe_dump(document, sort_keys=False))
    return path


def _same_runs(path: Path, outcome) -> list:
    """Every experiment the study simulated, as sweep points, rebuilt from its stored trials."""
    import optuna

    setup = Setup(load_tune(path), path.parent)
    points = setup.baseline_points()
    where = storage(outcome.directory / JOURNAL)
    best = {}
    for space, summary in zip(setup.spaces, outcome.summaries):
        study = optuna.load_study(study_name=f"{setup.tune.name}:{space.tuned.tuned_name}", storage=where)
        for trial in study.trials:
            entry = space.candidate(trial.params)
            points += [setup.training_point(entry, c, s, trial.number) for c, s in setup.training]
        if summary.best_params is not None:
            best[summary.label] = space.candidate(summary.best_params)
    points += setup.held_out_points(best)
    return list({p.key: p for p in points}.values())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run (the study's: 60)")
    parser.add_argument("--budget", type=int, default=21, help="evaluations per controller")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as scratch:  # compiles the robots once (cached per process) for both
        Setup(load_tune(_config(Path(scratch), args.duration, args.budget)), Path(scratch))
    for repeat in range(args.repeats):
        with tempfile.TemporaryDirectory() as scratch:
            scratch = Path(scratch)
            path = _config(scratch, args.duration, args.budget)
            started = time.perf_counter()
            outcome = run_tune(path, out=scratch / "study", progress=False)
            study = time.perf_counter() - started
            points = _same_runs(path, outcome)
            assert len(points) == outcome.evaluated, (len(points), outcome.evaluated)
            started = time.perf_counter()
            execute(points, PointStore(scratch / "sweep"), load_tune(path).batch_points, InlineExecutor())
            sweep = time.perf_counter() - started
        rows.append((study, sweep, study / sweep, len(points)))
        print(f"repeat {repeat + 1}: study {study:.2f} s, sweep {sweep:.2f} s, ratio {study / sweep:.3f}", flush=True)
    print(machine())
    print(f"\n{rows[0][3]} experiments of {args.duration:g} s (5 controllers, budget {args.budget}), in-process\n")
    print("| repeat | study (s) | sweep of the same runs (s) | study / sweep |")
    print("|---|---|---|---|")
    for k, (study, sweep, ratio, _) in enumerate(rows):
        print(f"| {k + 1} | {study:.2f} | {sweep:.2f} | {ratio:.3f} |")
    medians = [statistics.median(r[i] for r in rows) for i in range(3)]
    print(f"| median | {medians[0]:.2f} | {medians[1]:.2f} | {medians[2]:.3f} (target ≤ 1.1) |")


if __name__ == "__main__":
    main()
