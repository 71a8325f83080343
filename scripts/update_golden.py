"""Refresh the golden MSE file of the CI regression, on purpose.

    python scripts/update_golden.py

Runs configs/paper.yaml over one period (mrrsim.experiment.regression) and rewrites
tests/golden/paper_short.json, printing what moved. Commit the new file with a message that
says why the numbers changed.
"""

from __future__ import annotations

from pathlib import Path

from mrrsim.experiment.regression import current_mse, diff_table, differences, read_golden, write_golden

GOLDEN = Path(__file__).resolve().parent.parent / "tests" / "golden" / "paper_short.json"


def main() -> None:
    mse = current_mse()
    if GOLDEN.exists():
        print(diff_table(differences(mse, read_golden(GOLDEN))))
    write_golden(GOLDEN, mse)
    print(f"wrote {GOLDEN}")


if __name__ == "__main__":
    main()
