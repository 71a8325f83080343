"""The CI regression on MSE: configs/paper.yaml over one period of its reference, against a
committed golden file (tests/golden/paper_short.json), refreshed on purpose by
scripts/update_golden.py."""

from __future__ import annotations

import json
from pathlib import Path

from mrrsim.config import load_experiment
from mrrsim.experiment.suite import run_suite
from mrrsim.resources import configs_dir

#: One period of the 0.05 Hz reference: all ten runs of the paper suite, short.
OVERRIDES = ["sim.duration=20"]
#: Relative tolerance on each MSE. Runs are bit-identical on one machine and path; this leaves
#: room for another CPU's rounding or the other kernels' path (sim.kernels), where a one-ulp
#: difference can flip an encoder count. Measured on the NumPy path: Kp = 150 one ulp up
#: (150.00000000000003) moves the perpendicular T1 varying joint 2 MSE by 0.35 % (its dead zone
#: switches adaptation on and off at a threshold) and T1 fixed joint 2 by 0.013 %; the compiled
#: path moves T1 fixed joint 2 by 0.019 %. 1 % is above those and below the controllers' differences.
RTOL = 1e-2


def current_mse(kernels: str = "numba") -> dict[str, dict[str, list[float]]]:
    """robot -> controller -> MSE per joint (deg²) of the short paper suite, its controllers on
    the ``kernels`` path (sim.kernels)."""
    config = load_experiment(configs_dir() / "paper.yaml", [*OVERRIDES, f"sim.kernels={kernels}"])
    out: dict[str, dict[str, list[float]]] = {}
    for r in run_suite(config, progress=False):
        if r.metrics is None:
            raise RuntimeError(f"regression run {r.robot} / {r.controller} failed: {r.failure}")
        out.setdefault(r.robot, {})[r.controller] = [float(v) for v in r.metrics.mse_deg2]
    return out


def differences(
    current: dict, golden: dict, rtol: float = RTOL
) -> list[tuple[str, str, int, float | None, float | None, bool]]:
    """(robot, controller, joint, golden, current, ok) for every MSE in either."""
    rows = []
    for robot in sorted(set(golden) | set(current)):
        for name in sorted(set(golden.get(robot, {})) | set(current.get(robot, {}))):
            g, c = golden.get(robot, {}).get(name), current.get(robot, {}).get(name)
            for j in range(max(len(g or []), len(c or []))):
                gv = g[j] if g is not None and j < len(g) else None
                cv = c[j] if c is not None and j < len(c) else None
                ok = gv is not None and cv is not None and abs(cv - gv) <= rtol * abs(gv) + 1e-12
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


def read_golden(path: Path) -> dict:
    return json.loads(path.read_text())["mse_deg2"]


def write_golden(path: Path, mse: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    doc = {
        "about": "MSE (deg²) of configs/paper.yaml with "
        + ", ".join(OVERRIDES)
        + "; refresh with scripts/update_golden.py",
        "rtol": RTOL,
        "mse_deg2": mse,
    }
    path.write_text(json.dumps(doc, indent=2) + "\n")
