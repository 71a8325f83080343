"""A sweep's figures from its results table: heatmaps over two axes, lines against one axis,
distributions over the points (PlotSpec). Failed runs leave gaps; where several points share
the plotted axis values (other axes, seeds), the mean is drawn."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mrrsim.config.sweep import PlotSpec  # noqa: E402
from mrrsim.record.results import slug  # noqa: E402
from mrrsim.sweep.table import joint_count  # noqa: E402

LABELS = {
    "mse_deg2": "MSE (deg²)",
    "pim_percent": "PIm (%)",
    "rms_torque_nm": "RMS torque (N·m)",
    "max_abs_error_deg": "max |e| (deg)",
}


def _numeric(values: list[Any]) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def _levels(values: list[Any]) -> list[Any]:
    """The distinct values of an axis, in numeric order if they are numbers."""
    distinct = list(dict.fromkeys(values))
    return sorted(distinct) if _numeric(distinct) else sorted(distinct, key=str)


def _mean_by(rows: list[dict], keys: tuple[str, ...], column: str) -> dict[tuple, float]:
    groups: dict[tuple, list[float]] = {}
    for r in rows:
        value = r.get(column)
        if value is not None and r["status"] == "done":
            groups.setdefault(tuple(r[k] for k in keys), []).append(value)
    return {k: float(np.mean(v)) for k, v in groups.items()}


def plot(spec: PlotSpec, table: list[dict[str, Any]], directory: Path, title: str) -> list[Path]:
    """The figures of one spec, as PNGs in ``directory``: one per robot (per controller too, for heatmaps)."""
    joints = joint_count(table)
    if not joints:
        return []
    robots = list(dict.fromkeys(r["robot"] for r in table if r["robot"] is not None))
    controllers = list(dict.fromkeys(r["controller"] for r in table if r["controller"] is not None))
    draw = {"heatmap": _heatmaps, "line": _line, "distribution": _distribution}[spec.kind]
    out = []
    for robot in robots:
        mine = [r for r in table if r["robot"] == robot]
        for fig, name in draw(spec, mine, controllers, joints, f"{title}: {LABELS[spec.metric]}", robot):
            path = directory / f"{slug(name)}.png"
            fig.savefig(path, dpi=110)
            plt.close(fig)
            out.append(path)
    return out


def _panels(joints: int):
    """A figure with one panel per joint."""
    fig, axes = plt.subplots(1, joints, figsize=(5 * joints, 4), squeeze=False, constrained_layout=True)
    return fig, axes[0]


def _heatmaps(spec: PlotSpec, mine: list[dict], controllers: list[str], joints: int, title: str, robot: str):
    """Per controller: the metric's mean over the (x, y) grid, a panel per joint."""
    xs, ys = _levels([r[spec.x] for r in mine]), _levels([r[spec.y] for r in mine])
    for controller in controllers:
        sel = [r for r in mine if r["controller"] == controller]
        if not sel:
            continue
        fig, axes = _panels(joints)
        for j, ax in enumerate(axes):
            mean = _mean_by(sel, (spec.x, spec.y), f"{spec.metric}_j{j + 1}")
            grid = np.array([[mean.get((x, y), np.nan) for x in xs] for y in ys])
            image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
            if grid.size <= 100 and np.isfinite(grid).any():  # small grids carry their numbers
                middle = (np.nanmin(grid) + np.nanmax(grid)) / 2  # dark text on viridis's light half
                for (row, col), value in np.ndenumerate(grid):
                    if np.isfinite(value):
                        shade = "k" if value > middle else "w"
                        ax.text(col, row, f"{value:.3g}", ha="center", va="center", fontsize=7, color=shade)
            ax.set_xticks(range(len(xs)), [f"{x:.3g}" if isinstance(x, float) else x for x in xs], rotation=90)
            ax.set_yticks(range(len(ys)), [f"{y:.3g}" if isinstance(y, float) else y for y in ys])
            ax.set_xlabel(spec.x)
            ax.set_ylabel(spec.y)
            ax.set_title(f"joint {j + 1}")
            fig.colorbar(image, ax=ax, label=LABELS[spec.metric])
        fig.suptitle(f"{title}, {robot}, {controller} (blank: failed)")
        yield fig, f"heatmap_{spec.metric}_{spec.x}_{spec.y}_{robot}_{controller}"


def _line(spec: PlotSpec, mine: list[dict], controllers: list[str], joints: int, title: str, robot: str):
    """The metric's mean against x, a line per controller, a panel per joint."""
    fig, axes = _panels(joints)
    for j, ax in enumerate(axes):
        for controller in controllers:
            mean = _mean_by([r for r in mine if r["controller"] == controller], (spec.x,), f"{spec.metric}_j{j + 1}")
            xs = sorted(mean)
            ax.plot([x[0] for x in xs], [mean[x] for x in xs], marker="o", label=controller)
        ax.set_xlabel(spec.x)
        ax.set_ylabel(LABELS[spec.metric])
        ax.set_title(f"joint {j + 1}")
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"{title} against {spec.x}, {robot}")
    yield fig, f"line_{spec.metric}_{spec.x}_{robot}"


def _distribution(spec: PlotSpec, mine: list[dict], controllers: list[str], joints: int, title: str, robot: str):
    """The metric's distribution over the points, a box per controller, a panel per joint."""
    fig, axes = _panels(joints)
    for j, ax in enumerate(axes):
        column = f"{spec.metric}_j{j + 1}"
        data = [
            [r[column] for r in mine if r["controller"] == c and r["status"] == "done" and column in r]
            for c in controllers
        ]
        ax.boxplot(data, tick_labels=controllers)
        ax.tick_params(axis="x", rotation=30)
        ax.set_ylabel(LABELS[spec.metric])
        ax.set_title(f"joint {j + 1}")
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle(f"{title} over {len({r['point'] for r in mine})} points, {robot}")
    yield fig, f"distribution_{spec.metric}_{robot}"
