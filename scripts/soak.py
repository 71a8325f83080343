"""The soak suite: configs/sweeps/soak.yaml run (or resumed) as a sweep, then judged.

    python scripts/soak.py [--set KEY=VALUE ...] [--out DIR] [--workers N]

Writes, beside the sweep's own files in DIR (default logs/sweeps/soak): ``soak.md`` (every run's
four checks, mrrsim.analysis.soak), ``soak_intervals.csv`` (MSE, RMS torque and max |Θ − Θ₀|
per interval, run and joint) and ``drift_<point>_<robot>.png`` (the drift curves). Prints the
checks and exits 1 if any run fails one.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path


from mrrsim.analysis.soak import checks_table, soak_checks
from mrrsim.experiment.report import INTERVAL_SERIES, drift_figures
from mrrsim.record import slug
from mrrsim.resources import configs_dir
from mrrsim.sweep.points import points
from mrrsim.sweep.run import load_sweep, run_sweep
from mrrsim.sweep.store import PointStore


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a key of the sweep")
    parser.add_argument("--out", type=Path, default=None, help="output directory (default logs/sweeps/soak)")
    parser.add_argument("--workers", type=int, default=None, help="Dask worker processes (default: in-process)")
    args = parser.parse_args()
    path = configs_dir() / "sweeps" / "soak.yaml"
    outcome = run_sweep(path, args.set, args.out, args.workers)
    sweep = load_sweep(path, args.set)
    every = points(sweep, path.parent)
    store = PointStore(outcome.directory / "points")
    records = [r for r in (store.load(p.key) for p in every) if r is not None]
    checks = soak_checks(records, every[0].config.baseline)
    table = checks_table(checks)
    failed = sum(not c.passed for c in checks)
    text = f"# {sweep.name}: the soak checks\n\n{table}\n\n{len(checks) - failed} of {len(checks)} run joints pass.\n"
    (outcome.directory / "soak.md").write_text(text)
    _write_intervals(records, outcome.directory / "soak_intervals.csv")
    for record in records:
        point = "_".join(f"{k}{v}" for k, v in record["values"].items())
        label = ", " + ", ".join(f"{k} = {v}" for k, v in record["values"].items())
        drift_figures(record["runs"], outcome.directory, f"drift_{slug(point)}", label)
    print(text)
    return 1 if failed else 0


def _write_intervals(records: list[dict], path: Path) -> None:
    with path.open("w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["point", "robot", "controller", "joint", "interval_start_s", *(q for q, _ in INTERVAL_SERIES)])
        for record in records:
            point = ";".join(f"{k}={v}" for k, v in record["values"].items())
            for run in record["runs"]:
                m = run.get("intervals")
                if m is None:
                    continue
                for i, start in enumerate(m["start_s"]):
                    for j in range(len(m["mse_deg2"][i])):
                        values = [m[q][i][j] if q in m else "" for q, _ in INTERVAL_SERIES]
                        out.writerow([point, run["robot"], run["controller"], j + 1, start, *values])


if __name__ == "__main__":
    sys.exit(main())
