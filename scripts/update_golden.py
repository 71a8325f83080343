"""Refresh a golden MSE file of the CI regression, on purpose.

    python scripts/update_golden.py                    # paper.json: the main job's MSEs and tolerances
    python scripts/update_golden.py --tolerances-only  # keep the MSEs, measure the tolerances again
    python scripts/update_golden.py --file paper_handtuned_short.json  # another golden file

Runs the file's config with its overrides (``GOLDENS`` in mrrsim.experiment.regression: the main
job, configs/paper.yaml; or the hand-tuned suite over one period), and once more per rounding probe
(the config's Kp and Kd one ulp up and down) to measure each cell's tolerance, then rewrites
tests/experiment/golden/FILE, printing what moved. Commit the new file with a message that says why
the numbers changed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mrrsim.experiment.regression import (
    GOLDENS,
    current_mse,
    diff_table,
    differences,
    read_golden,
    tolerances,
    write_golden,
)

DIRECTORY = Path(__file__).resolve().parent.parent / "tests" / "experiment" / "golden"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tolerances-only", action="store_true", help="keep the golden MSEs; measure the tolerances")
    parser.add_argument("--file", choices=list(GOLDENS), default="paper.json", help="the golden file")
    args = parser.parse_args()
    path, golden = DIRECTORY / args.file, GOLDENS[args.file]
    mse = current_mse(golden)
    rtol = tolerances(mse, golden)
    if path.exists():
        committed, _ = read_golden(path)
        print(diff_table(differences(mse, committed, rtol)))
        if args.tolerances_only:
            mse = committed
    write_golden(path, mse, rtol, golden)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
