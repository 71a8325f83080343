"""Benchmark every inference engine on the 9-rule, 2-input MacVicar-Whelan controller.

Each figure is a full controller evaluation (memberships, firing intervals, rule outputs,
engine) through ``FuzzySystem.evaluate``: the latency of one call for a batch of 1 and of 2
(one input per joint of the 2-DOF robot), and the throughput on a batch of 10^5 inputs.
Figures are medians over repeats, on one core (BLAS threads pinned to 1).

    python scripts/bench_fuzzy.py [--repeats 15] [--batch 100000]
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from _timing import machine  # noqa: E402

from mrrsim.fuzzy import ENGINES, FuzzySystem, macvicar_whelan_rule_base  # noqa: E402

PARAMS = {("m", "n"): {"m": 0.001, "n": 0.0012}, ("q",): {"q": 0.5}, (): {}}
#: Issue targets: engine -> (max µs for a batch of 2, min evaluations/s on the large batch).
TARGETS = {"tsk5": (25.0, 1e6), "km": (None, 3e5)}


def _per_call_seconds(fn, x, calls: int, repeats: int) -> float:
    """Median over ``repeats`` of the mean time of ``calls`` back-to-back calls."""
    fn(x)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn(x)
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--batch", type=int, default=100_000)
    parser.add_argument("--calls", type=int, default=2000, help="calls per latency repeat")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    x_big = rng.uniform(-1.0, 1.0, size=(args.batch, 2))
    x1, x2 = x_big[:1], x_big[:2]
    print(machine())
    print(f"9-rule 2-input controller; medians of {args.repeats} repeats; large batch {args.batch:,}\n")
    header = f"{'engine':<10} {'batch 1 (µs)':>13} {'batch 2 (µs)':>13} {'evals/s (large)':>16}  target"
    print(header)
    print("-" * len(header))
    for name, spec in ENGINES.items():
        rule_base = macvicar_whelan_rule_base("t1" if spec.type1_only else "it2")
        evaluate = FuzzySystem(rule_base, name, **PARAMS[spec.params]).evaluate
        lat1 = _per_call_seconds(evaluate, x1, args.calls, args.repeats) * 1e6
        lat2 = _per_call_seconds(evaluate, x2, args.calls, args.repeats) * 1e6
        rate = 1.0 / _per_call_seconds(evaluate, x_big, 1, args.repeats) * args.batch
        verdict = ""
        if name in TARGETS:
            max_lat, min_rate = TARGETS[name]
            checks = []
            if max_lat is not None:
                checks.append(f"batch 2 <= {max_lat:g} µs: {'met' if lat2 <= max_lat else 'MISSED'}")
            checks.append(f">= {min_rate:.0e}/s: {'met' if rate >= min_rate else 'MISSED'}")
            verdict = "; ".join(checks)
        print(f"{name:<10} {lat1:13.1f} {lat2:13.1f} {rate:16,.0f}  {verdict}")


if __name__ == "__main__":
    main()
