"""Compare the paper suite's cost on two source trees: scripts/bench_loop.py run on each in turn,
interleaved, so that both see the same machine load.

    git worktree add /tmp/old <commit>
    python scripts/bench_versions.py --old /tmp/old --new . --repeats 9

Each repeat runs the tree's own ``scripts/bench_loop.py --repeats INNER`` once per tree (old first,
then new, alternating the order every repeat) with that tree first on PYTHONPATH, and reads its
suite wall time and its suite / floor ratio. Prints the per-tree medians and the median of new/old ratio pairs.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

#: bench_loop's lines before the compiled path (suite wall; floor wall and suite / floor) and since
#: (suite wall, ÷ replay, ÷ floor; floor wall).
SUITE = re.compile(r"^paper suite \(mrrsim run, recording off\)\s+([\d.]+)", re.M)
FLOOR = re.compile(r"^physics floor \(same Batch, no controller\)\s+([\d.]+)\s+([\d.]+)", re.M)
COMPILED = re.compile(r"^paper suite, compiled \(numba\), recording off\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)", re.M)


def own_data(tree: Path) -> None:
    """Make ``tree``'s sources find their own configs and models. ``mrrsim.resources`` asks for
    the packages ``mrrsim.configs`` and ``mrrsim.models``, which an editable install of another
    checkout maps to that checkout's folders; links inside the tree's ``mrrsim/`` come first on
    PYTHONPATH, so each tree runs its own paper.yaml."""
    for name in ("configs", "models"):
        link = tree.resolve() / "mrrsim" / name
        if not link.exists():
            link.symlink_to(Path("..") / name)


def measure(tree: Path, duration: float, inner: int) -> tuple[float, float, float]:
    """(suite s, floor s, suite / floor) of one bench_loop run on ``tree``'s sources (its medians
    over ``inner`` interleaved repeats)."""
    own_data(tree)
    env = {**os.environ, "PYTHONPATH": f"{tree.resolve()}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    script = tree.resolve() / "scripts" / "bench_loop.py"
    cmd = [sys.executable, str(script), "--repeats", str(inner), "--duration", str(duration), "--ticks", "300"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, cwd=tree).stdout
    suite, floor, compiled = SUITE.search(out), FLOOR.search(out), COMPILED.search(out)
    if compiled is not None and floor is not None:
        return float(compiled.group(1)), float(floor.group(1)), float(compiled.group(3))
    if suite is None or floor is None:
        raise RuntimeError(f"unexpected bench_loop output on {tree}:\n{out}")
    return float(suite.group(1)), float(floor.group(1)), float(floor.group(2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", type=Path, required=True, help="source tree of the old code")
    parser.add_argument("--new", type=Path, default=Path("."), help="source tree of the new code")
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument(
        "--inner", type=int, default=1, help="repeats inside each bench_loop run (its median; 3 steadies a noisy machine)"
    )
    args = parser.parse_args()
    rows: dict[str, list[tuple[float, float, float]]] = {"old": [], "new": []}
    for k in range(args.repeats):
        order = ("old", "new") if k % 2 == 0 else ("new", "old")
        for name in order:
            rows[name].append(measure(getattr(args, name), args.duration, args.inner))
        print(f"repeat {k + 1}: " + ", ".join(f"{n} {rows[n][-1][2]:.3f}" for n in ("old", "new")), flush=True)
    print(f"\n{'tree':<6} {'suite (s)':>10} {'floor (s)':>10} {'suite/floor':>12}   median of {args.repeats}")
    for name in ("old", "new"):
        suite, floor, ratio = (statistics.median(v) for v in zip(*rows[name]))
        print(f"{name:<6} {suite:10.2f} {floor:10.2f} {ratio:12.3f}")
    pairs = [n[2] / o[2] for n, o in zip(rows["new"], rows["old"])]
    print(f"\nnew / old suite-floor ratio: median {statistics.median(pairs):.3f} (target <= 1.03)")


if __name__ == "__main__":
    main()
