"""Refresh the golden MSE file of the CI regression, on purpose.

    python scripts/update_golden.py                    # the MSEs and their tolerances
    python scripts/update_golden.py --tolerances-only  # keep the MSEs, measure the tolerances again

Runs configs/paper.yaml over one period (mrrsim.experiment.regression), and once more per
rounding probe (Kp and Kd one ulp up and down) to measure each cell's tolerance, then rewrites
tests/experiment/golden/paper_short.json, printing what moved. Commit the new file with a message that says
why the numbers changed.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mrrsim.experiment.regression import current_mse, diff_table, differences, read_golden, tolerances, write_golden

GOLDEN = Path(__file__).resolve().parent.parent / "tests" / "experiment" / "golden" / "paper_short.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tolerances-only", action="store_true", help="keep the golden MSEs; measure the tolerances")
    args = parser.parse_args()
    mse = current_mse()
    rtol = tolerances(mse)
    if GOLDEN.exists():
        golden, _ = read_golden(GOLDEN)
        print(diff_table(differences(mse, golden, rtol)))
        if args.tolerances_only:
            mse = golden
    write_golden(GOLDEN, mse, rtol)
    print(f"wrote {GOLDEN}")


if __name__ == "__main__":
    main()
