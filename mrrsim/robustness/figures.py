"""Figures of the robustness examples: per input, the allowable deviation at every sampling
point (what R (5.27) is the minimum of) for each system, the fits themselves for one-input
functions, and for Examples 4–5 the plant's response against its models' at the largest
deviation."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mrrsim.config.robustness import FunctionExample, PlantExample  # noqa: E402
from mrrsim.fuzzy import FuzzySystem  # noqa: E402
from mrrsim.plots import save  # noqa: E402
from mrrsim.robustness.allowable import allowable_deviations  # noqa: E402


def function_figure(example: FunctionExample, result, directory: Path, truth: Callable, stem: str = "") -> Path:
    """``<stem or name>_allowances.png``: per input, the allowance / ΔY_des at each point (first ΔY_des,
    closed form, equal to the LPs) for every system; with one input, the fits above."""
    x, k, dy = result.x, result.x.shape[1], min(example.dy_des)
    one = k == 1
    size = (max(8, 6 * k), 7 if one else 4)
    fig, axes = plt.subplots(2 if one else 1, k, figsize=size, squeeze=False, constrained_layout=True)
    caps = ([example.alpha] * k, [example.beta] * k)
    for name, (base, m, n, _) in result.systems.items():
        ratio = allowable_deviations(base, m, n, x, dy, *caps, method="closed").per_point / dy
        for j in range(k):
            order = np.argsort(x[:, j])
            axes[-1][j].plot(
                x[order, j], ratio[order, j], ".-", ms=3, lw=0.8, label=f"{name} (R = {ratio[:, j].min():.3g})"
            )
        if one:
            grid = np.linspace(x.min(), x.max(), 400)[:, None]
            axes[0][0].plot(grid[:, 0], FuzzySystem(base, "tsk5", m=m, n=n).evaluate(grid), lw=1, label=name)
    if one:
        grid = np.linspace(x.min(), x.max(), 400)
        axes[0][0].plot(grid, truth(grid), "k--", lw=1, label=f"f = {example.function}")
        axes[0][0].plot(x[:, 0], truth(x[:, 0]), "k.", ms=3, label="sampling points")
        axes[0][0].set_ylabel("y")
        axes[0][0].legend(fontsize=8)
        axes[0][0].set_title("the fits")
    for j in range(k):
        axes[-1][j].set_xlabel(f"x{j + 1}")
        axes[-1][j].set_ylabel(f"allowance / ΔY_des at ΔY_des = {dy:g}")
        axes[-1][j].grid(alpha=0.3)
    axes[-1][0].legend(fontsize=8)
    fig.suptitle(f"{example.title or example.name}\nallowable input deviation per point (R is its minimum)")
    return save(fig, directory / f"{stem or example.name}_allowances.png", tight=False)


def plant_figure(example: PlantExample, found, directory: Path) -> Path:
    """``<name>_plant.png``: y(k) of the plant and ŷ(k) of each system's models fed the largest
    deviation, and their errors."""
    k = np.arange(len(found.truth))
    delta = max(example.deviations)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, constrained_layout=True)
    top.plot(k, found.truth, "k", lw=1.5, label="plant, true f")
    for name, response in found.responses.items():
        top.plot(k, response[-1], lw=0.9, label=name)
        bottom.plot(k, found.truth - response[-1], lw=0.9, label=name)
    top.set_ylabel("y")
    top.legend(fontsize=8)
    bottom.set_ylabel("y − ŷ")
    bottom.set_xlabel("k")
    bottom.grid(alpha=0.3)
    fig.suptitle(f"{example.title or example.name}: models fed u(k)(1 + {delta:g})")
    return save(fig, directory / f"{example.name}_plant.png", tight=False)
