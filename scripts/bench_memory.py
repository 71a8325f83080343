"""Peak memory of the paper suite against its duration: ``mrrsim run`` as a user runs it
(recording on, figures on), each duration in a fresh process.

    python scripts/bench_memory.py [--durations 60 3600] [--no-record]

Prints each duration's wall time, peak RSS and recording size, and the peak RSS against the
first duration's (target for 3600 s against 60 s, recording on: <= 1.3).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time

from _timing import machine

CHILD = """
import json, resource, sys
from pathlib import Path
from mrrsim.config import load_experiment
from mrrsim.experiment import run
from mrrsim.resources import configs_dir
duration, logs, record = float(sys.argv[1]), Path(sys.argv[2]), sys.argv[3] == "1"
config = load_experiment(configs_dir() / "paper_handtuned.yaml", [f"sim.duration={duration}"])
outcome = run(config, logs, record=record, figures=True, progress=False)
size = sum(p.stat().st_size for p in outcome.directory.rglob("*") if p.is_file())
print(json.dumps({"peak_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "bytes": size}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[60.0, 3600.0])
    parser.add_argument("--no-record", action="store_true", help="run without MCAP and Rerun recordings")
    args = parser.parse_args()
    print(f"{machine()}; recording {'off' if args.no_record else 'on'}\n")
    print(f"{'duration (s)':>12} {'wall (s)':>9} {'peak RSS (MiB)':>15} {'run dir (MiB)':>14} {'RSS / first':>12}")
    first = None
    for duration in args.durations:
        with tempfile.TemporaryDirectory() as logs:
            started = time.perf_counter()
            child = subprocess.run(
                [sys.executable, "-c", CHILD, str(duration), logs, "0" if args.no_record else "1"],
                capture_output=True,
                text=True,
            )
            if child.returncode:
                raise SystemExit(f"the {duration:g} s run failed:\n{child.stderr}")
            out = child.stdout
            wall = time.perf_counter() - started
        result = json.loads(out.strip().splitlines()[-1])
        peak = result["peak_kib"] / 1024
        first = first or peak
        print(f"{duration:12g} {wall:9.1f} {peak:15.0f} {result['bytes'] / 2**20:14.0f} {peak / first:12.2f}")


if __name__ == "__main__":
    main()
