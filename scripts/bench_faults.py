"""Benchmark what fault tolerance costs: a results.json checkpoint, and recovering a killed run's files.

Runs the paper suite once with recording on, then times (medians): rewriting results.json
atomically as a checkpoint does after every block, and ``mrrsim recover`` on copies of the
recordings cut at 90 % of their length (as a kill leaves them: no summary, no footer).

    python scripts/bench_faults.py [--duration 60] [--repeats 5]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from _timing import machine, median_time

from mrrsim.config import load_experiment
from mrrsim.experiment import run
from mrrsim.experiment.checkpoint import Checkpoint
from mrrsim.record.recover import RECOVERABLE
from mrrsim.resources import configs_dir


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", [f"sim.duration={args.duration}"])
    with tempfile.TemporaryDirectory() as scratch:
        started = time.perf_counter()
        outcome = run(config, Path(scratch) / "logs", figures=False, progress=False)
        suite = time.perf_counter() - started
        checkpoint = Checkpoint(outcome.directory, config)
        checkpoint.results = outcome.results
        write = median_time(checkpoint.write, args.repeats)
        blocks = config.sim.n_ticks / config.record.block_ticks * 2  # two batches of the suite
        print(machine())
        print(f"paper suite, {args.duration:g} s, recording on: {suite:.2f} s wall; medians of {args.repeats}\n")
        print(f"{'what':<48} {'median':>10}  note")
        print(
            f"{'results.json checkpoint (atomic, fsync)':<48} {write * 1e3:>8.2f} ms  "
            f"{blocks:.0f} per suite: {blocks * write / suite * 100:.2f} % of its wall time"
        )
        for suffix, (_, recover) in RECOVERABLE.items():
            files = sorted(outcome.directory.glob(f"*{suffix}"))
            size = sum(p.stat().st_size for p in files)

            def recover_all() -> None:
                cut = Path(scratch) / "cut"
                shutil.rmtree(cut, ignore_errors=True)
                cut.mkdir()
                for p in files:
                    data = p.read_bytes()
                    (cut / p.name).write_bytes(data[: int(len(data) * 0.9)])
                for p in sorted(cut.iterdir()):
                    recover(p)

            seconds = median_time(recover_all, args.repeats)
            print(
                f"{f'recover {len(files)} {suffix} cut at 90 %':<48} {seconds:>8.2f} s   "
                f"{size * 0.9 / seconds / 2**20:.1f} MiB/s"
            )


if __name__ == "__main__":
    main()
