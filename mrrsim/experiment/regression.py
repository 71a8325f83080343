"""The CI regression on MSE: the main job (configs/paper.yaml) and the hand-tuned suite
(configs/paper_handtuned.yaml, one period of its reference) against committed golden files
(tests/experiment/golden/, :data:`GOLDENS`), refreshed on purpose by scripts/update_golden.py."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Sequence

from mrrsim.config import load_experiment
from mrrsim.experiment.suite import run_suite
from mrrsim.resources import configs_dir

#: Each cell's tolerance is its measured rounding sensitivity times SAFETY, and at least its golden
#: file's floor (FLOOR unless :attr:`Golden.floor` says otherwise).
#: The sensitivity is the largest relative move of that MSE when Kp or Kd moves one ulp up or down
#: (:func:`rounding_probes`): runs are bit-identical on one machine, and a one-ulp difference (another
#: CPU's rounding) can flip an encoder count, which moves a cell whose dead zone switches adaptation
#: on and off at a threshold far more than the others (the hand-tuned suite's perpendicular T1
#: varying joint 2: 0.35 %).
SAFETY = 4.0
FLOOR = 1e-4

Cells = dict[str, dict[str, list[float]]]


@dataclasses.dataclass(frozen=True)
class Golden:
    """What a golden file holds: the MSEs of ``config`` (in configs/) run with ``overrides``, each
    within max(``floor``, SAFETY × its rounding sensitivity)."""

    config: str
    overrides: tuple[str, ...] = ()
    about: str = ""
    floor: float = FLOOR


#: The golden files (in tests/experiment/golden/): ``paper.json`` the main job, configs/paper.yaml
#: on the thesis's plant, over its full 60 s window (the README's table is held to it). Its floor is
#: 1e-5: with no dead zone and no noise its cells move at most 5.1e-10 under the rounding probes,
#: while Kd, m and the rate range × 1.005 each move a cell by only 2.2–3.5e-5 (friction and a high Kp
#: dominate this plant), under the 1e-4 floor;
#: ``paper_handtuned_short.json`` the hand-tuned suite on the invented robot over one period of its
#: reference; ``paper_handtuned_short_lowpass.json`` the same with the rate estimator it ran before
#: the observer (the backward difference through the 10 Hz low-pass), its numbers unchanged since.
GOLDENS: dict[str, Golden] = {
    "paper.json": Golden("paper.yaml", (), "the main job", floor=1e-5),
    "paper_handtuned_short.json": Golden("paper_handtuned.yaml", ("sim.duration=20",), "one period of the reference"),
    "paper_handtuned_short_lowpass.json": Golden(
        "paper_handtuned.yaml",
        ("sim.duration=20", "sensor.rate={kind: lowpass, cutoff_hz: 10.0}"),
        "one period, the former 10 Hz low-pass rate estimate",
    ),
}


def rounding_probes(golden: Golden) -> list[str]:
    """The config's Kp and Kd, each one ulp up and one ulp down, as overrides."""
    tuning = load_experiment(configs_dir() / golden.config, list(golden.overrides)).tuning
    return [
        f"tuning.{key}={value!r}"
        for key, base in (("kp", tuning.kp), ("kd", tuning.kd))
        for value in (math.nextafter(base, math.inf), math.nextafter(base, -math.inf))
    ]


def current_mse(golden: Golden, overrides: Sequence[str] = ()) -> Cells:
    """robot -> controller -> MSE per joint (deg²) of ``golden``'s suite, with ``overrides`` too."""
    config = load_experiment(configs_dir() / golden.config, [*golden.overrides, *overrides])
    out: Cells = {}
    for r in run_suite(config, progress=False):
        if r.metrics is None:
            raise RuntimeError(f"regression run {r.robot} / {r.controller} failed: {r.failure}")
        out.setdefault(r.robot, {})[r.controller] = [float(v) for v in r.metrics.mse_deg2]
    return out


def tolerances(mse: Cells, golden: Golden) -> Cells:
    """Each cell's relative tolerance: max(its floor, SAFETY × its largest relative move under
    :func:`rounding_probes`), from one suite of ``golden`` per probe."""
    moved = [current_mse(golden, [probe]) for probe in rounding_probes(golden)]
    return {
        robot: {
            name: [
                max(golden.floor, SAFETY * max(abs(p[robot][name][j] - v) / abs(v) for p in moved))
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


def write_golden(path: Path, mse: Cells, rtol: Cells, golden: Golden) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "about": f"MSE (deg²) of configs/{golden.config}"
        + (f" with {', '.join(golden.overrides)}" if golden.overrides else "")
        + f" ({golden.about}); refresh with scripts/update_golden.py",
        "tolerance": f"per cell, relative: max({golden.floor:g}, {SAFETY:g} x the largest relative move of that MSE over "
        f"the suite run with {', '.join(rounding_probes(golden))} (Kp and Kd one ulp up and down))",
        "rtol": rtol,
        "mse_deg2": mse,
    }
    path.write_text(json.dumps(doc, indent=2) + "\n")
