"""Benchmark Chapter 5's analysis on Example 3's size: 3 inputs × 4 sets = 64 rules, 500 points.

    python scripts/bench_robustness.py [--repeats 3] [--points 500]

The IT2 system uses the thesis's Example 3 sets (Tables 5.8–5.9) with m = n = 0.1 and
consequents fitted by (5.44) to f(x, y, z) = (1 + x^−0.5 + y^−1 + z^−1.5)² on seeded points in
[1, 6]³ (64 × 4 = 256 consequents need more than 100 points). Timed: the sensitivities
(5.19)–(5.20) at every point, and the allowable deviations (5.24)–(5.26) with the two HiGHS LPs
per point and with their closed form, plus R (5.27). The design step is not timed. Target: the
analysis under 5 s.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np
import scipy
from _timing import machine, median_time

from mrrsim.fuzzy import LinearConsequents, RuleBase, gaussian_uncertain_std
from mrrsim.fuzzy.identification import least_squares, regressors
from mrrsim.robustness import allowable_deviations, robustness_index, sensitivities

MEANS = [[1.125, 2.796, 4.346, 5.968], [1.063, 2.701, 4.299, 5.91], [4.299, 1.539, 4.27, 5.935]]
SIGMA_UPPER = [[0.8780, 0.8050, 0.7788, 0.8605], [0.9092, 0.8351, 0.8641, 0.8402], [0.7066, 0.7703, 0.9170, 0.8302]]
SIGMA_LOWER = [[0.6079, 0.5573, 0.5392, 0.5957], [0.6295, 0.5782, 0.5982, 0.5817], [0.4891, 0.5333, 0.6349, 0.5747]]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--points", type=int, default=500)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    x = rng.uniform(1, 6, (args.points, 3))
    y = (1 + x[:, 0] ** -0.5 + x[:, 1] ** -1 + x[:, 2] ** -1.5) ** 2
    terms = [
        [gaussian_uncertain_std(mu, lo, up) for mu, lo, up in zip(*row)] for row in zip(MEANS, SIGMA_LOWER, SIGMA_UPPER)
    ]
    rules = np.array(list(itertools.product(range(4), repeat=3)))
    probe = RuleBase(terms, rules, LinearConsequents(np.zeros((len(rules), 4))))
    phi_l, phi_u = regressors(*probe.firing_interval(x), x)
    theta, error = least_squares(phi_l, phi_u, y, 0.1, 0.1)
    base = RuleBase(terms, rules, LinearConsequents(theta.reshape(4, -1).T))

    print(f"{machine()}, scipy {scipy.__version__}; medians of {args.repeats}")
    print(f"{len(rules)} rules, {args.points} points, fit e = {np.sqrt(error):.4g}\n")
    print(f"{'step':<52} {'wall (s)':>9}")
    rows = {
        "sensitivities (5.19)-(5.20), all points": lambda: sensitivities(base, 0.1, 0.1, x),
        "allowances (5.24)-(5.26) + R (5.27), HiGHS LPs": lambda: robustness_index(
            allowable_deviations(base, 0.1, 0.1, x, 0.01, [1.0] * 3, [1.0] * 3), 0.01
        ),
        "allowances + R, closed form": lambda: robustness_index(
            allowable_deviations(base, 0.1, 0.1, x, 0.01, [1.0] * 3, [1.0] * 3, method="closed"), 0.01
        ),
    }
    for label, fn in rows.items():
        print(f"{label:<52} {median_time(fn, args.repeats):>9.3f}")
    print("target: the analysis (sensitivities + LP allowances) under 5 s")


if __name__ == "__main__":
    main()
