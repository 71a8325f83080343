"""The CI regression on MSE: configs/paper.yaml over one period of its reference, against
committed golden files (tests/experiment/golden/, :data:`GOLDENS`), refreshed on purpose by
scripts/update_golden.py."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Sequence

from mrrsim.config import load_experiment
from mrrsim.experiment.suite import run_suite
from mrrsim.resources import configs_dir

#: One period of the 0.05 Hz reference: all ten runs of the paper suite, short.
OVERRIDES = ["sim.duration=20"]
#: Each cell's tolerance is its measured rounding sensitivity times SAFETY, and at least FLOOR.
#: The sensitivity is the largest relative move of that MSE when Kp or Kd moves one ulp up or down
#: (:data:`ROUNDING_PROBES`): runs are bit-identical on one machine, and a one-ulp difference (another
#: CPU's rounding) can flip an encoder count, which moves a cell whose dead zone switches adaptation
#: on and off at a threshold far more than the others (perpendicular T1 varying joint 2: 0.35 %).
SAFETY = 4.0
FLOOR = 1e-4
#: The paper's Kp = 150 and Kd = 15, each one ulp up and one ulp down.
ROUNDING_PROBES = [
    f"tuning.{key}={value!r}"
    for key, base in (("kp", 150.0), ("kd", 15.0))
    for value in (math.nextafter(base, math.inf), math.nextafter(base, -math.inf))
]

Cells = dict[str, dict[str, list[float]]]

#: The golden files (in tests/experiment/golden/) and the overrides of configs/paper.yaml each
#: holds: ``paper_short.json`` what the config runs; ``paper_short_lowpass.json`` the rate
#: estimator it ran before the observer (the backward difference through the 10 Hz low-pass),
#: its file unchanged since then.
GOLDENS: dict[str, list[str]] = {
    "paper_short.json": [],
    "paper_short_lowpass.json": ["sensor.rate={kind: lowpass, cutoff_hz: 10.0}"],
}


def current_mse(overrides: Sequence[str] = ()) -> Cells:
    """robot -> controller -> MSE per joint (deg²) of the short paper suite, with ``overrides``."""
    config = load_experiment(configs_dir() / "paper.yaml", [*OVERRIDES, *overrides])
    out: Cells = {}
    for r in run_suite(config, progress=False):
        if r.metrics is None:
            raise RuntimeError(f"regression run {r.robot} / {r.controller} failed: {r.failure}")
        out.setdefault(r.robot, {})[r.controller] = [float(v) for v in r.metrics.mse_deg2]
    return out


def tolerances(mse: Cells, overrides: Sequence[str] = ()) -> Cells:
    """Each cell's relative tolerance: max(FLOOR, SAFETY × its largest relative move under
    :data:`ROUNDING_PROBES`), from one short suite with ``overrides`` per probe."""
    moved = [current_mse([*overrides, probe]) for probe in ROUNDING_PROBES]
    return {
        robot: {
            name: [
                max(FLOOR, SAFETY * max(abs(p[robot][name][j] - v) / abs(v) for p in moved))
                for j, v in enumerate(values)
            ]
            for name, values in controllers.items()
        }
        for robot, controllers in mse.items()
    }


def differences(
    current: Cells, golden: Cells, rtol: Cells
) -> list[tuple[str, str, int, float | None, float | None, bool]]:
    """(robot, controller, joint, golden, current, ok) for every MSE in either, each within its
    cell's relative tolerance in ``rtol``."""
    rows = []
    for robot in sorted(set(golden) | set(current)):
        for name in sorted(set(golden.get(robot, {})) | set(current.get(robot, {}))):
            g, c = golden.get(robot, {}).get(name), current.get(robot, {}).get(name)
            for j in range(max(len(g or []), len(c or []))):
                gv = g[j] if g is not None and j < len(g) else None
                cv = c[j] if c is not None and j < len(c) else None
                tol = rtol.get(robot, {}).get(name, [])
                ok = gv is not None and cv is not None and j < len(tol) and abs(cv - gv) <= tol[j] * abs(gv) + 1e-12
                rows.append((robot, name, j + 1, gv, cv, ok))
    return rows


def diff_table(rows: list[tuple[str, str, int, float | None, float | None, bool]]) -> str:
    """A readable table of the MSEs that moved (or all rows, marked)."""

    def fmt(v):
        return "missing" if v is None else f"{v:.6f}"

    lines = [f"{'robot':<14} {'controller':<12} joint {'golden':>12} {'current':>12} {'change':>9}"]
    for robot, name, j, g, c, ok in rows:
        change = "" if g is None or c is None else f"{(c - g) / g * 100:+.3f}%"
        lines.append(
            f"{robot:<14} {name:<12} {j:>5} {fmt(g):>12} {fmt(c):>12} {change:>9}{'' if ok else '  <-- outside tolerance'}"
        )
    return "\n".join(lines)


def read_golden(path: Path) -> tuple[Cells, Cells]:
    """The golden MSEs and each cell's relative tolerance."""
    doc = json.loads(path.read_text())
    return doc["mse_deg2"], doc["rtol"]


def write_golden(path: Path, mse: Cells, rtol: Cells, overrides: Sequence[str] = ()) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "about": "MSE (deg²) of configs/paper.yaml with "
        + ", ".join([*OVERRIDES, *overrides])
        + "; refresh with scripts/update_golden.py",
        "tolerance": f"per cell, relative: max({FLOOR:g}, {SAFETY:g} x the largest relative move of that MSE over "
        f"the short suite run with {', '.join(ROUNDING_PROBES)} (Kp and Kd one ulp up and down))",
        "rtol": rtol,
        "mse_deg2": mse,
    }
    path.write_text(json.dumps(doc, indent=2) + "\n")
