"""Benchmark the LMI work of Chapter 3: each case's solves, and Algorithm 2 on a 40 × 40 grid.

    python scripts/bench_stability.py [--repeats 5] [--grid 40]

1. For each of cases a–d (configs/stability/), the median wall time of solving each
   certificate at the case's tuning with cvxpy + Clarabel (problem built and solved afresh):
   case a's (3.85)–(3.87) and its vertex LMIs at (m′, n′) = (0.2, 0.2); cases b–d's reduced set
   H_t and vertex set of all G_ijl. Target: under 2 s each.
2. Algorithm 2 for case a over a uniform grid × grid of (m′, n′) in the thesis's bounds, for
   each certificate: one DPP problem re-solved per point, plus the transient criterion for the
   feasible points. Target: under 60 s on 2 cores.
"""

from __future__ import annotations

import argparse
import time

import cvxpy
import numpy as np

from _timing import machine, median_time

from mrrsim.config import read_yaml, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.resources import configs_dir
from mrrsim.stability.lmi import solve
from mrrsim.stability.mimo import TsLoop, continuous_lmis, discrete_lmis, reduced_set, vertex_set
from mrrsim.stability.siso import thesis_lmis, vertex_lmis
from mrrsim.stability.weights import Weights
from mrrsim.stability.siso_case import algorithm2, loop_and_sets


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--grid", type=int, default=40)
    args = parser.parse_args()
    folder = configs_dir() / "stability"
    print(f"{machine()}, cvxpy {cvxpy.__version__}; medians of {args.repeats}\n")
    print(f"{'case':<8} {'certificate':<34} {'LMIs':>5} {'solve (s)':>10}  status")

    case_a = validate(read_yaml(folder / "case_a.yaml"), SisoStabilityCase, "case_a")
    loop, sets = loop_and_sets(case_a)
    for label, build in (("(3.85)-(3.87)", thesis_lmis), ("vertex LMIs of the loop", vertex_lmis)):
        lmis = build(loop, Weights(case_a.m, case_a.n, 0.2, 0.2))
        wall = median_time(lambda: solve(lmis, loop.order), args.repeats)
        print(f"{'a':<8} {label:<34} {len(lmis):>5} {wall:>10.3f}  {solve(lmis, loop.order).status}")

    for name, schema in (("b", PendulumCase), ("c", TsCase), ("d", TsCase)):
        case = validate(read_yaml(folder / f"case_{name}.yaml"), schema, name)
        ts = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
        form = discrete_lmis if getattr(case, "kind", "") == "car" else continuous_lmis
        for label, matrices in (("reduced set H_t", reduced_set), ("vertex set G_ijl", vertex_set)):
            lmis = form(matrices(ts, Weights(m_prime=case.m_prime, n_prime=case.n_prime)))
            wall = median_time(lambda: solve(lmis, ts.order), args.repeats)
            print(f"{name:<8} {label:<34} {len(lmis):>5} {wall:>10.3f}  {solve(lmis, ts.order).status}")

    grid_mp = np.linspace(*case_a.grid.m_prime, args.grid)
    grid_np = np.linspace(*case_a.grid.n_prime, args.grid)
    print(
        f"\nAlgorithm 2, case a, {args.grid} × {args.grid} grid over m′ ∈ {list(case_a.grid.m_prime)}, n′ ∈ {list(case_a.grid.n_prime)}"
    )
    print(f"{'certificate':<34} {'wall (s)':>9} {'feasible':>9}  choice (least Σx²)")
    for name, label in (("thesis", "(3.85)-(3.87)"), ("vertex", "vertex LMIs of the loop")):
        start = time.perf_counter()
        feasible, best = algorithm2(loop, sets, case_a, name, grid_mp, grid_np)
        wall = time.perf_counter() - start
        chosen = "none" if best is None else f"m′ = {best[0]:.3f}, n′ = {best[1]:.3f}"
        print(f"{label:<34} {wall:>9.1f} {int(feasible.sum()):>5}/{feasible.size}  {chosen}")


if __name__ == "__main__":
    main()
