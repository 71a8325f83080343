"""A sweep's results table: one row per point × robot × controller with every axis value and
metric (per joint as ``<metric>_j<k>``), as CSV and Parquet, and a summary over the points."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

METRICS = ("mse_deg2", "pim_percent", "rms_torque_nm", "max_abs_error_deg")


def _cell(value: Any) -> Any:
    """Axis values as table cells: numbers and strings as they are, anything else as JSON."""
    return value if isinstance(value, (int, float, str, bool)) or value is None else json.dumps(value)


def rows(records: list[dict[str, Any]], axes: list[str]) -> list[dict[str, Any]]:
    out = []
    for record in records:
        head = {"point": record["key"], **{a: _cell(record["values"][a]) for a in axes}}
        if not record["runs"]:  # the batch failed before any run
            out.append({**head, "robot": None, "controller": None, "status": "failed", "failure": record["failure"]})
        for run in record["runs"]:
            row = {**head, "robot": run["robot"], "controller": run["controller"]}
            row["status"] = "failed" if run.get("failed") else "done"
            row["failure"] = run.get("failure")
            for metric in METRICS:
                for j, value in enumerate(run.get(metric) or []):
                    row[f"{metric}_j{j + 1}"] = value
            out.append(row)
    return out


def columns(table: list[dict[str, Any]]) -> list[str]:
    names: dict[str, None] = {}
    for row in table:
        names.update(dict.fromkeys(row))
    return list(names)


def write_tables(table: list[dict[str, Any]], directory: Path) -> tuple[Path, Path]:
    """results.csv and results.parquet (missing metrics empty / null)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = columns(table)
    csv_path, parquet_path = directory / "results.csv", directory / "results.parquet"
    with csv_path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        writer.writerows(table)
    pq.write_table(pa.Table.from_pylist([{n: row.get(n) for n in names} for row in table]), parquet_path)
    return csv_path, parquet_path


def joint_count(table: list[dict[str, Any]]) -> int:
    return max((int(n.rsplit("_j", 1)[1]) for n in columns(table) if n.startswith("mse_deg2_j")), default=0)


def mean_interval(values: np.ndarray, level: float = 0.95) -> str:
    """The finite values' mean ± the half-width of its Student-t ``level`` interval, as a cell
    (the mean alone for one value, "–" for none)."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if len(x) > 1:
        half = stats.t.ppf(0.5 + level / 2, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x))
        return f"{x.mean():.4g} ± {half:.2g}"
    return f"{x.mean():.4g}" if len(x) else "–"


def summary(table: list[dict[str, Any]], metric: str = "mse_deg2", level: float = 0.95) -> str:
    """Per robot and controller: the mean of ``metric`` over the points with a Student-t
    confidence interval, per joint; then, per robot and joint, the controllers ranked by mean
    and how often (over the points) each beats the next one down."""
    done = [r for r in table if r["status"] == "done"]
    joints = joint_count(table)
    lines = [f"Mean {metric} over the points, ± half-width of the {level:.0%} confidence interval (Student t).", ""]
    robots = list(dict.fromkeys(r["robot"] for r in done))
    controllers = list(dict.fromkeys(r["controller"] for r in done))
    heads = " | ".join(f"joint {j + 1}" for j in range(joints))
    lines += [f"| robot | controller | points | {heads} |", "|---|---|---|" + "---|" * joints]
    values: dict[tuple[str, str], np.ndarray] = {}
    for robot in robots:
        for controller in controllers:
            sel = [r for r in done if r["robot"] == robot and r["controller"] == controller]
            if not sel:
                continue
            v = np.array([[r.get(f"{metric}_j{j + 1}", math.nan) for j in range(joints)] for r in sel], dtype=float)
            values[robot, controller] = v
            cells = [mean_interval(v[:, j], level) for j in range(joints)]
            lines.append(f"| {robot} | {controller} | {len(sel)} | " + " | ".join(cells) + " |")
    lines += ["", "Ordering by mean (lower first); in brackets, the share of points where each beats the next.", ""]
    for robot in robots:
        for j in range(joints):
            per_point = {}
            for r in done:
                if r["robot"] == robot and f"{metric}_j{j + 1}" in r:
                    per_point.setdefault(r["point"], {})[r["controller"]] = r[f"{metric}_j{j + 1}"]
            order = sorted(
                (c for c in controllers if (robot, c) in values), key=lambda c: np.nanmean(values[robot, c][:, j])
            )
            shown = []
            for better, worse in zip(order, order[1:]):
                both = [p for p in per_point.values() if better in p and worse in p]
                share = np.mean([p[better] < p[worse] for p in both]) if both else math.nan
                shown.append(f"{better} <({share:.0%})")
            if order:
                lines.append(f"- {robot}, joint {j + 1}: " + " ".join(shown + [order[-1]]))
    return "\n".join(lines)
