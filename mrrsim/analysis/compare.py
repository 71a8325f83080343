"""Two runs' results side by side: MSE per robot, controller and joint, with the change."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def load_results(run_dir: str | Path) -> dict[str, Any]:
    path = Path(run_dir) / "results.json"
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir}: no results.json (is it a run directory of `mrrsim run`?)")
    return json.loads(path.read_text())


def _index(doc: dict[str, Any]) -> dict[tuple[str, str], dict[str, Any]]:
    return {(r["robot"], r["controller"]): r for r in doc["runs"]}


def compare_table(a: dict[str, Any], b: dict[str, Any], label_a: str = "A", label_b: str = "B") -> str:
    """A Markdown table of MSE (deg²) and PIm (%) per joint for runs A and B, and B − A."""
    ia, ib = _index(a), _index(b)
    keys = list(dict.fromkeys([*ia, *ib]))
    n_joints = max((len(r.get("mse_deg2", [])) for r in [*ia.values(), *ib.values()]), default=0)
    head = ["robot", "controller"]
    for j in range(1, n_joints + 1):
        head += [
            f"j{j} MSE {label_a}",
            f"j{j} MSE {label_b}",
            f"j{j} Δ MSE",
            f"j{j} PIm {label_a}",
            f"j{j} PIm {label_b}",
        ]
    lines = [
        f"{label_a}: {a['name']} (window {a['window_s']}), {label_b}: {b['name']} (window {b['window_s']}); MSE in deg², PIm in %.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]

    def cell(run, field, j, fmt):
        if run is None:
            return "absent"
        if run.get("failed"):
            return "failed"
        values = run.get(field)
        return "–" if values is None or j >= len(values) else format(values[j], fmt)

    for key in keys:
        ra, rb = ia.get(key), ib.get(key)
        cells = list(key)
        for j in range(n_joints):
            ma, mb = cell(ra, "mse_deg2", j, ".4f"), cell(rb, "mse_deg2", j, ".4f")
            try:
                delta = f"{float(mb) - float(ma):+.4f}"
            except ValueError:
                delta = "–"
            cells += [ma, mb, delta, cell(ra, "pim_percent", j, ".2f"), cell(rb, "pim_percent", j, ".2f")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
