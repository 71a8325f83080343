"""Each cell of Tables 4.3/4.4 beside the thesis's: ours ÷ the thesis's, the calibration's predicted
range, and the thesis's claims (Sec. 4.4.2) marked holds or fails per cell.

A cell is one robot × controller × joint MSE (4.52), in deg². The predicted range of a cell is the
min–max of that cell over the plants of the calibration's protocol (``configs/calibrate/thesis_plant/
protocol_results.csv``: the thesis's protocol, Sec. 4.4.1, each plant with its own tuned m and n)
other than the first, which is the centre that ``configs/paper.yaml`` runs: the centre's own range
would hold it by construction.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
from typing import Any, Callable, Iterable, Mapping

from mrrsim.analysis.thesis import TABLES_4_3_4_4
from mrrsim.resources import configs_dir

#: The protocol's table, within ``configs/``.
PROTOCOL_RESULTS = ("calibrate", "thesis_plant", "protocol_results.csv")

#: The thesis's controllers by the names ``configs/paper.yaml`` gives them.
PD, T1_FIXED, T1_VARYING, IT2_FIXED, IT2_VARYING = "PD", "T1 fixed", "T1 varying", "IT2 fixed", "IT2 varying"
FUZZY = (T1_FIXED, T1_VARYING, IT2_FIXED, IT2_VARYING)


@functools.cache
def _protocol_rows() -> tuple[dict[str, str], ...]:
    with (configs_dir().joinpath(*PROTOCOL_RESULTS)).open(newline="") as f:
        return tuple(csv.DictReader(f))


@functools.cache
def predicted_ranges() -> dict[str, dict[str, list[tuple[float, float]]]]:
    """robot → controller → per joint (min, max) MSE (deg²) over the protocol's plants but the
    first (the centre)."""
    rows = _protocol_rows()
    centre = rows[0]["plant"]
    values: dict[str, dict[str, dict[int, list[float]]]] = {}
    for row in rows:
        if row["plant"] != centre:
            cell = values.setdefault(row["robot"], {}).setdefault(row["controller"], {})
            cell.setdefault(int(row["joint"]), []).append(float(row["mse_deg2"]))
    return {
        robot: {name: [(min(v), max(v)) for _, v in sorted(joints.items())] for name, joints in controllers.items()}
        for robot, controllers in values.items()
    }


def plants_in_range() -> int:
    """How many plants the predicted ranges span."""
    return len({row["plant"] for row in _protocol_rows()}) - 1


@dataclasses.dataclass(frozen=True)
class Cell:
    """One MSE of ours beside the thesis's printed one, with the predicted range (None if none)."""

    robot: str
    controller: str
    joint: int
    ours: float
    thesis: float
    predicted: tuple[float, float] | None

    @property
    def ratio(self) -> float:
        """Ours ÷ the thesis's."""
        return self.ours / self.thesis

    @property
    def inside(self) -> bool | None:
        """Whether ours lies in the predicted range (None without one)."""
        return None if self.predicted is None else self.predicted[0] <= self.ours <= self.predicted[1]

    def as_dict(self) -> dict[str, object]:
        return {
            "thesis_mse_deg2": self.thesis,
            "ratio": self.ratio,
            "predicted_mse_deg2": None if self.predicted is None else list(self.predicted),
            "inside": self.inside,
        }


MSE = Mapping[tuple[str, str], list[float]]
"""(robot, controller) → MSE per joint (deg²) of the runs that finished."""


def finished_mse(results: Iterable[Any]) -> dict[tuple[str, str], list[float]]:
    """:data:`MSE` of run results (``robot``, ``controller``, ``metrics``: None for a run that failed)."""
    return {(r.robot, r.controller): [float(v) for v in r.metrics.mse_deg2] for r in results if r.metrics is not None}


def cells(mse: MSE, robot: str) -> list[Cell]:
    """Every cell of ``robot``'s runs that the thesis printed, in the thesis's row order."""
    printed, ranges = TABLES_4_3_4_4.get(robot, {}), predicted_ranges().get(robot, {})
    out = []
    for controller, (thesis, _) in printed.items():
        ours = mse.get((robot, controller))
        if ours is None:
            continue
        for j, (value, reference) in enumerate(zip(ours, thesis)):
            band = ranges.get(controller)
            out.append(Cell(robot, controller, j + 1, value, reference, band[j] if band and j < len(band) else None))
    return out


def _beats(a: str, b: str) -> Callable[[Mapping[str, float]], bool]:
    return lambda m: m[a] < m[b]


#: The thesis's claims on Tables 4.3/4.4 (Sec. 4.4.2), each on one cell (a robot's joint): name,
#: the controllers it compares, and whether it holds on that cell's MSEs (lower is better).
CLAIMS: list[tuple[str, tuple[str, ...], Callable[[Mapping[str, float]], bool]]] = [
    ("every fuzzy controller beats PD", (PD, *FUZZY), lambda m: all(m[c] < m[PD] for c in FUZZY)),
    (
        "varying beats fixed (T1 and IT2)",
        FUZZY,
        lambda m: m[T1_VARYING] < m[T1_FIXED] and m[IT2_VARYING] < m[IT2_FIXED],
    ),
    ("IT2 fixed beats T1 fixed", (IT2_FIXED, T1_FIXED), _beats(IT2_FIXED, T1_FIXED)),
    ("IT2 varying beats T1 varying", (IT2_VARYING, T1_VARYING), _beats(IT2_VARYING, T1_VARYING)),
    ("IT2 varying is the best of the five", (PD, *FUZZY), lambda m: all(m[IT2_VARYING] < m[c] for c in (PD, *FUZZY[:3]))),
]


def claims(mse: MSE, robots: list[str]) -> dict[str, dict[str, bool | None]]:
    """claim → cell label (``parallel j1``) → whether it holds on ``robots``' runs (None where a
    controller it compares did not run)."""
    out: dict[str, dict[str, bool | None]] = {}
    for name, needs, holds in CLAIMS:
        row: dict[str, bool | None] = {}
        for robot in robots:
            joints = max((len(v) for (r, _), v in mse.items() if r == robot), default=0)
            for j in range(joints):
                values = {c: mse[(robot, c)][j] for c in needs if (robot, c) in mse}
                row[f"{robot} j{j + 1}"] = holds(values) if len(values) == len(needs) else None
        out[name] = row
    return out


def thesis_claims() -> dict[str, dict[str, bool | None]]:
    """The claims on the thesis's own printed MSEs (each holds on every cell there)."""
    printed = {(robot, c): list(mse) for robot, rows in TABLES_4_3_4_4.items() for c, (mse, _) in rows.items()}
    return claims(printed, list(TABLES_4_3_4_4))
