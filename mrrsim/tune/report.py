"""A study's outputs: ``best.yaml``, the summary tables (training and held-out, beside the
hand-tuned values and the thesis's), and the figures (convergence, parameter slices)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mrrsim.analysis.thesis import TABLES_4_3_4_4
from mrrsim.config import load_experiment
from mrrsim.experiment.rule_export import export_controller, file_stem
from mrrsim.sweep.table import mean_interval, rows

LEVEL = 0.95


@dataclasses.dataclass(frozen=True)
class StudySummary:
    """One controller's study as it stands."""

    label: str
    evaluations: int
    feasible: int
    start_objective: float | None
    """The hand-tuned start's training objective (None if it broke a constraint)."""
    best_objective: float | None
    best_number: int | None
    best_params: dict[str, float] | None
    history: list[tuple[float | None, bool]]
    """Per evaluation in trial order: (objective or None, feasible)."""
    params: list[tuple[dict[str, float], float | None, bool]]
    """Per evaluation: (parameters, objective, feasible)."""


def write_best(document: dict[str, Any], path: Path, header: str) -> Path:
    """best.yaml: an experiment config, with a comment saying where it came from."""
    comment = "".join(f"# {line}\n".replace("# \n", "#\n") for line in header.splitlines())
    path.write_text(comment + yaml.safe_dump(document, sort_keys=False, allow_unicode=True))
    return path


def export_rule_bases(best: Path, labels: list[str], directory: Path) -> tuple[list[Path], list[str]]:
    """Each tuned fuzzy controller of the experiment config ``best`` written to ``best-<label>.fis``
    beside it, and a line per controller saying what was written or why it could not be (an engine
    or set MATLAB's format cannot express)."""
    config = load_experiment(best)
    written, notes = [], []
    for cfg in config.controllers:
        if cfg.name not in labels or not hasattr(cfg, "sugeno_system"):
            continue
        path = directory / f"best-{file_stem(cfg.name)}.fis"
        try:
            written.append(export_controller(config, cfg.name, path))
            theta = " (its Θ₀, the consequents before adaptation)" if cfg.adapts else ""
            notes.append(f"- {cfg.name}: {path.name}{theta}")
        except ValueError as err:
            notes.append(f"- {cfg.name}: not written: {err}")
    return written, notes


def training_table(summaries: list[StudySummary]) -> str:
    lines = [
        "| tuned controller | evaluations | feasible | hand-tuned start | best | best at | best parameters |",
        "|---|---|---|---|---|---|---|",
    ]
    for s in summaries:
        start = "infeasible" if s.start_objective is None else f"{s.start_objective:.4g}"
        best = "none feasible" if s.best_objective is None else f"{s.best_objective:.4g}"
        at = "–" if s.best_number is None else f"#{s.best_number}"
        params = ", ".join(f"{k} = {v:.4g}" for k, v in (s.best_params or {}).items()) or "–"
        lines.append(f"| {s.label} | {s.evaluations} | {s.feasible} | {start} | {best} | {at} | {params} |")
    return "\n".join(lines)


def held_out_table(records: list[dict[str, Any]], conditions: list[str], joints: int) -> str:
    """Per held-out condition, robot and controller: MSE (mean ± 95 % interval over the seeds), PIm
    against the hand-tuned baseline and RMS torque (means), and the thesis's MSE for the
    hand-tuned controllers (Tables 4.3/4.4: 60 s, noise-free)."""
    every = rows(records, ["condition", "seed"])
    table = [r for r in every if r["status"] == "done"]
    heads = (
        [f"MSE j{j + 1} (deg²)" for j in range(joints)]
        + [f"PIm j{j + 1} (%)" for j in range(joints)]
        + [f"RMS τ j{j + 1} (N·m)" for j in range(joints)]
        + [f"thesis MSE j{j + 1}" for j in range(joints)]
    )
    out = []
    for condition in conditions:
        here = [r for r in table if r["condition"] == condition]
        seeds = sorted({r["seed"] for r in here})
        out += [
            f"### {condition} ({len(seeds)} seeds: {', '.join(map(str, seeds))})",
            "",
            f"MSE: mean ± half-width of the {LEVEL:.0%} Student-t interval over the seeds; PIm and RMS τ: means. "
            "Thesis: Tables 4.3/4.4 (60 s, noise-free, its own tuning), beside the hand-tuned rows.",
            "",
            "| robot | controller | " + " | ".join(heads) + " |",
            "|---|---|" + "---|" * len(heads),
        ]
        for robot in dict.fromkeys(r["robot"] for r in here):
            for controller in dict.fromkeys(r["controller"] for r in here):
                sel = [r for r in here if r["robot"] == robot and r["controller"] == controller]
                if not sel:
                    continue

                def column(metric: str, j: int) -> np.ndarray:
                    return np.array([r.get(f"{metric}_j{j + 1}", np.nan) for r in sel], dtype=float)  # noqa: B023

                cells = [mean_interval(column("mse_deg2", j), LEVEL) for j in range(joints)]
                for metric in ("pim_percent", "rms_torque_nm"):
                    for j in range(joints):
                        x = column(metric, j)
                        cells.append(f"{np.nanmean(x):.3g}" if np.isfinite(x).any() else "–")
                thesis = TABLES_4_3_4_4.get(robot, {}).get(controller)
                cells += [f"{thesis[0][j]:.4g}" if thesis and j < 2 else "–" for j in range(joints)]
                out.append(f"| {robot} | {controller} | " + " | ".join(cells) + " |")
        failed = [r for r in every if r["status"] != "done" and r["condition"] == condition]
        if failed:
            out += [
                "",
                f"{len(failed)} run(s) failed: "
                + "; ".join(f"{r['controller']} seed {r['seed']}: {r['failure']}" for r in failed),
            ]
        out.append("")
    return "\n".join(out)


def write_figures(summaries: list[StudySummary], spaces: dict[str, list[Any]], directory: Path) -> list[Path]:
    """convergence.png (best feasible objective against evaluations, one curve per controller) and
    one slices_<label>.png per controller (each evaluation's objective against each parameter)."""
    import matplotlib

    matplotlib.use("Agg")  # files only
    from mrrsim.record.results import slug

    paths = [_convergence(summaries, directory / "convergence.png")]
    for s in summaries:
        paths.append(_slices(s, spaces[s.label], directory / f"slices_{slug(s.label)}.png"))
    return paths


def _convergence(summaries: list[StudySummary], path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for s in summaries:
        best, curve = np.inf, []
        for objective, feasible in s.history:
            if feasible and objective is not None:
                best = min(best, objective)
            curve.append(best if np.isfinite(best) else np.nan)
        ax.step(np.arange(1, len(curve) + 1), curve, where="post", label=s.label)
    ax.set(xlabel="evaluations", ylabel="best feasible training objective", yscale="log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper right", framealpha=0.8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _slices(s: StudySummary, parameters: list[Any], path: Path) -> Path:
    """Every evaluation's objective against each parameter (infeasible ones as crosses at the top)."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullLocator

    cols = min(4, len(parameters))
    n_rows = -(-len(parameters) // cols)
    fig, axes = plt.subplots(n_rows, cols, figsize=(3.2 * cols, 2.6 * n_rows), squeeze=False)
    # fixed margins: a constrained layout of 12 log-scaled panels took ~1 s per figure
    height = 2.6 * n_rows  # in: half an inch below the axes, 0.45 in above for the title
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.5 / height, top=1 - 0.45 / height, wspace=0.3, hspace=0.6)
    feasible = [(p, o) for p, o, ok in s.params if ok and o is not None]
    infeasible = [p for p, _, ok in s.params if not ok]
    top = max((o for _, o in feasible), default=1.0)
    for k, parameter in enumerate(parameters):
        ax = axes[k // cols][k % cols]
        ax.scatter([p[parameter.key] for p, _ in feasible], [o for _, o in feasible], s=12, label="feasible")
        xs = [p[parameter.key] for p in infeasible]
        ax.scatter(xs, [top] * len(xs), s=14, marker="x", c="tab:red", label="infeasible (drawn at the top)")
        if s.best_params is not None:
            ax.axvline(s.best_params[parameter.key], color="k", lw=0.8, ls="--")
        ax.set(xlabel=parameter.key, xscale="log" if parameter.scale == "log" else "linear", yscale="log")
        ax.set_xlim(parameter.low, parameter.high)
        for axis in (ax.xaxis, ax.yaxis):  # log axes' minor ticks: overlapping labels, and half the drawing time
            axis.set_minor_locator(NullLocator())
    for k in range(len(parameters), n_rows * cols):
        axes[k // cols][k % cols].axis("off")
    axes[0][0].set_ylabel("training objective")
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{s.label}: every evaluation (dashed: best)")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
