"""Refresh the golden MSE file of the CI regression, on purpose.

    python scripts/update_golden.py                    # the MSEs and their tolerances
    python scripts/update_golden.py --tolerances-only  # keep the MSEs, measure the tolerances again
    python scripts/update_golden.py --file paper_short_lowpass.json  # another golden file

Runs configs/paper.yaml over one period (mrrsim.experiment.regression) with the file's overrides
(``GOLDENS``), and once more per rounding probe (Kp and Kd one ulp up and down) to measure each
cell's tolerance, then rewrites tests/experiment/golden/FILE (default paper_short.json, what the
config runs), printing what moved. Commit the new file with a message that says why the numbers
changed.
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
    parser.add_argument("--file", choices=list(GOLDENS), default="paper_short.json", help="the golden file")
    args = parser.parse_args()
    path, overrides = DIRECTORY / args.file, GOLDENS[args.file]
    mse = current_mse(overrides)
    rtol = tolerances(mse, overrides)
    if path.exists():
        golden, _ = read_golden(path)
        print(diff_table(differences(mse, golden, rtol)))
        if args.tolerances_only:
            mse = golden
    write_golden(path, mse, rtol, overrides)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
