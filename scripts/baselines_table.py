"""The thesis's controllers against the baselines, on the thesis's plant: the tables of
docs/thesis.md's "Against the baselines" section.

    python scripts/baselines_table.py [--tuned logs/tune/baselines] [--write]

1. Hand-tuned, the main job's protocol (configs/baselines.yaml: 60 s, noise-free, one draw): each
   controller's MSE per robot and joint, its largest RMS and peak torque, and the sum of its MSEs
   again with every model-based controller's model wrong by the factors of the tuning study's
   held-out ``model-error`` condition (configs/tune/baselines.yaml), the plant unchanged.
2. Tuned (``--tuned``: the output directory of ``mrrsim tune configs/tune/baselines.yaml``): its
   ``best.yaml`` (the hand-tuned PD and every tuned controller) in the same protocol, likewise.
3. Both, on the study's held-out conditions: per condition, each controller's sum of MSEs over
   robots and joints, its mean over the seeds with the 95 % Student-t half-width, and its ratio to
   the tuned IT2 varying's, paired seed by seed (median, min–max over the seeds), with the largest
   RMS torque.

``--write`` puts them into docs/thesis.md between its baselines-table markers; otherwise they print.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import yaml
from scipy import stats

from mrrsim.config import load_experiment
from mrrsim.control.model_terms import needs_of
from mrrsim.experiment import run_suite

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "baselines.yaml"
STUDY = ROOT / "configs" / "tune" / "baselines.yaml"
PAGE = ROOT / "docs" / "thesis.md"
MARKERS = ("<!-- baselines-table:start -->", "<!-- baselines-table:end -->")
#: The tuned controller the others are paired against.
FUZZY = "IT2 varying tuned"


def wrong_factors() -> dict:
    """The factors of the tuning study's held-out ``model-error`` condition."""
    study = yaml.safe_load(STUDY.read_text())
    return next(c["model_scale"] for c in study["held_out"]["conditions"] if c["name"] == "model-error")


def _suite(path: Path, overrides: list[str]):
    config = load_experiment(path, overrides)
    return config, run_suite(config, progress=False)


def protocol_table(path: Path) -> str:
    """The suite of ``path`` in its own protocol, every model-based controller's model exact and
    then wrong: MSE per robot and joint, their sum, the sum with the model wrong, RMS and peak τ."""
    config, exact = _suite(path, [])
    factors = json.dumps(wrong_factors())
    wrong = [f"controllers.{c.name}.model.scale={factors}" for c in config.controllers if needs_of(c)]
    _, wrong_runs = _suite(path, wrong)
    labels = list(dict.fromkeys(r.robot for r in exact))
    cells = {(r.robot, r.controller): r.metrics for r in exact}
    wrong_sum = defaultdict(float)
    for r in wrong_runs:
        wrong_sum[r.controller] += float(np.sum(r.metrics.mse_deg2))
    head = " | ".join(f"{robot} j{j}" for robot in labels for j in (1, 2))
    lines = [
        f"| controller | model | {head} | Σ MSE | Σ MSE, model wrong | RMS τ (N·m) | peak τ (N·m) |",
        "|---|---|" + "---|" * (2 * len(labels) + 4),
    ]
    for cfg in config.controllers:
        metrics = [cells[robot, cfg.name] for robot in labels]
        mse = [f"{m:.4g}" for ms in metrics for m in ms.mse_deg2]
        total = sum(float(np.sum(m.mse_deg2)) for m in metrics)
        model = "exact" if needs_of(cfg) else "–"
        rms, peak = max(float(m.rms_torque.max()) for m in metrics), max(float(m.peak_torque.max()) for m in metrics)
        sat = " †" if any(m.saturated for m in metrics) else ""
        row = [cfg.name + sat, model, *mse, f"{total:.4g}", f"{wrong_sum[cfg.name]:.4g}", f"{rms:.1f}", f"{peak:.1f}"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def _held_out(directory: Path) -> dict:
    """(condition, controller) -> {seed: (Σ MSE, largest RMS τ)} from the study's held-out table."""
    out: dict = defaultdict(lambda: defaultdict(lambda: [0.0, 0.0]))
    with (directory / "held_out" / "results.csv").open() as f:
        for row in csv.DictReader(f):
            if row["status"] != "done":
                out[row["condition"], row["controller"]][int(row["seed"])][0] = float("nan")
                continue
            cell = out[row["condition"], row["controller"]][int(row["seed"])]
            cell[0] += float(row["mse_deg2_j1"]) + float(row["mse_deg2_j2"])
            cell[1] = max(cell[1], float(row["rms_torque_nm_j1"]), float(row["rms_torque_nm_j2"]))
    return out


def tuned(directory: Path) -> str:
    """Table 2: every controller, hand-tuned and tuned, on each held-out condition."""
    data = _held_out(directory)
    conditions = list(dict.fromkeys(c for c, _ in data))
    controllers = list(dict.fromkeys(k for _, k in data))
    lines = []
    for condition in conditions:
        fuzzy = data[condition, FUZZY]
        seeds = sorted(fuzzy)
        lines += [
            f"**{condition}** ({len(seeds)} seeds: {', '.join(map(str, seeds))})",
            "",
            f"| controller | Σ MSE (deg²), mean ± 95 % | ÷ {FUZZY}, paired: median (min–max) | RMS τ (N·m) |",
            "|---|---|---|---|",
        ]
        for name in controllers:
            runs = data[condition, name]
            total = np.array([runs[s][0] for s in seeds])
            half = stats.t.ppf(0.975, len(seeds) - 1) * total.std(ddof=1) / np.sqrt(len(seeds)) if len(seeds) > 1 else 0
            ratio = total / np.array([fuzzy[s][0] for s in seeds])
            rms = max(runs[s][1] for s in seeds)
            cells = [name, f"{total.mean():.4g} ± {half:.2g}", f"{np.median(ratio):.3g} ({ratio.min():.3g}–{ratio.max():.3g})",
                     f"{rms:.1f}"]  # fmt: skip
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tuned", type=Path, help="the output directory of mrrsim tune configs/tune/baselines.yaml")
    parser.add_argument("--write", action="store_true", help="write the tables into docs/thesis.md")
    args = parser.parse_args()
    blocks = ["Hand-tuned (configs/baselines.yaml), the main job's protocol: 60 s, noise-free, one draw each.", "",
              protocol_table(CONFIG), ""]  # fmt: skip
    if args.tuned is not None:
        blocks += [f"Tuned ({STUDY.relative_to(ROOT)}: best.yaml), in the same protocol:", "",
                   protocol_table(args.tuned / "best.yaml"), "",
                   "Hand-tuned and tuned, on the study's held-out conditions:", "", tuned(args.tuned)]  # fmt: skip
    text = "\n".join(blocks).rstrip() + "\n"
    if not args.write:
        sys.stdout.write(text)
        return 0
    page = PAGE.read_text()
    start, end = page.index(MARKERS[0]) + len(MARKERS[0]), page.index(MARKERS[1])
    PAGE.write_text(page[:start] + "\n" + text + page[end:])
    print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
