"""Rebuild the shipped thesis plant from its calibration study's committed outputs.

    python scripts/rebuild_thesis_plant.py          # rewrite the robot files and configs/paper.yaml's numbers
    python scripts/rebuild_thesis_plant.py --check  # exit 1 if a shipped file differs from the rebuild

Reads configs/calibrate/thesis_plant/ (accepted_plants.csv and protocol_results.csv, from
`mrrsim calibrate configs/calibrate/thesis_plant.yaml`), finds the centre of the accepted set again
(mrrsim.tune.plants.spread), rounds its numbers to 4 significant digits and writes
configs/robots/thesis_plant_parallel.yaml, configs/robots/thesis_plant_perpendicular.yaml and the
loop keys, gains and protocol-tuned m and n of configs/paper.yaml (its comments kept)
(mrrsim.tune.centre.rebuild). tests/tune/test_shipped_plant.py holds the shipped files to it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mrrsim.tune.centre import rebuild

ROOT = Path(__file__).resolve().parent.parent
CALIBRATE = ROOT / "configs" / "calibrate" / "thesis_plant.yaml"
STUDY = ROOT / "configs" / "calibrate" / "thesis_plant"
EXPERIMENT = ROOT / "configs" / "paper.yaml"


def shipped() -> dict[Path, str]:
    """Path -> text of every shipped file the study's outputs determine."""
    return rebuild(CALIBRATE, STUDY, EXPERIMENT)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only; exit 1 if a shipped file differs")
    args = parser.parse_args()
    differ = []
    for path, text in shipped().items():
        if path.read_text() != text:
            differ.append(path)
            if not args.check:
                path.write_text(text)
        print(f"{'differs' if path in differ else 'same'}{'' if args.check or path not in differ else ', rewritten'}: {path.relative_to(ROOT)}")
    return 1 if args.check and differ else 0


if __name__ == "__main__":
    sys.exit(main())
