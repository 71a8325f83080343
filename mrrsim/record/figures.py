"""The thesis's figures for a run, as PNG files (matplotlib, no display needed).

- Figs. 4.5–4.8 and 4.10–4.13: control effort τ of PD against the T1 controllers, and of PD
  against the IT2 controllers, per joint and configuration (``effort_<robot>_joint<j>_<group>.png``);
- Appendix B: the position errors of all controllers, per joint (``errors_<robot>_joint<j>.png``);
- the adapted consequent parameters Θ(t) of each varying-parameter controller
  (``theta_<robot>_<controller>.png``);
- for a run of more than one metrics interval, drift curves: MSE, RMS torque and max |Θ − Θ₀|
  per interval (``drift_<robot>.png``).

The functions take plain arrays (time, and one series per controller), so that the same
drawing serves traces in memory and, later, traces read back from recordings.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never open a window

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from mrrsim.record.results import slug  # noqa: E402

FloatArray = NDArray[np.float64]


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def series_figure(
    path: Path, t: FloatArray, series: dict[str, FloatArray], title: str, ylabel: str, xlabel: str = "time (s)"
) -> Path:
    """One plot of several named series against t (time in s, or a sample index with ``xlabel``)."""
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for name, values in series.items():
        ax.plot(t[: len(values)], values, label=name, linewidth=1.0)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def region_figure(
    path: Path, x: FloatArray, y: FloatArray, regions: dict[str, np.ndarray], xlabel: str, ylabel: str, title: str
) -> Path:
    """Where on an (x, y) grid each named boolean region (shape (len(y), len(x))) holds, side by side."""
    fig, axes = plt.subplots(1, len(regions), figsize=(4.2 * len(regions), 3.8), squeeze=False, sharey=True)
    for ax, (name, region) in zip(axes[0], regions.items()):
        ax.pcolormesh(x, y, region.astype(float), cmap="Greens", vmin=0, vmax=1.25, shading="nearest")
        ax.set_title(f"{name}: {int(region.sum())}/{region.size}", fontsize=9)
        ax.set_xlabel(xlabel)
    axes[0, 0].set_ylabel(ylabel)
    fig.suptitle(title, fontsize=10)
    return _save(fig, path)


def theta_figure(path: Path, t: FloatArray, theta: FloatArray, title: str) -> Path:
    """Θ(t) per joint: the 2M consequent parameters [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂] (4.27), shape (T, J, 2M)."""
    n_joints, size = theta.shape[1], theta.shape[2]
    fig, axes = plt.subplots(n_joints, 1, figsize=(8, 2.8 * n_joints), squeeze=False, sharex=True)
    for j, ax in enumerate(axes[:, 0]):
        for p in range(size):
            rule, which = p % (size // 2) + 1, 1 + p // (size // 2)
            ax.plot(t[: len(theta)], theta[:, j, p], linewidth=0.8, label=f"a{rule}_{which}")
        ax.set_ylabel(f"joint {j + 1}: Θ")
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_title(title)
    axes[0, 0].legend(loc="upper right", fontsize=6, ncol=6)
    axes[-1, 0].set_xlabel("time (s)")
    return _save(fig, path)


def write_figures(
    directory: Path,
    robot: str,
    t: FloatArray,
    torque: dict[str, FloatArray],
    error_deg: dict[str, FloatArray],
    effort_groups: dict[str, list[str]],
    baseline: str,
    theta: dict[str, FloatArray],
) -> list[Path]:
    """All figures of one robot. ``torque`` and ``error_deg`` map controller names to (T, J)
    arrays; ``effort_groups`` maps ``"T1"``/``"IT2"`` to controller names; ``theta`` maps the varying
    controllers to their (T, J, 2M) parameters."""
    paths = []
    n_joints = next(iter(torque.values())).shape[1]
    for j in range(n_joints):
        for group, names in effort_groups.items():
            shown = {n: torque[n][:, j] for n in [baseline, *names] if n in torque}
            if len(shown) > 1:
                paths.append(
                    series_figure(
                        directory / f"effort_{slug(robot)}_joint{j + 1}_{group.lower()}.png",
                        t,
                        shown,
                        f"Control effort of {baseline} and {group} controllers, joint {j + 1}: {robot}",
                        "τ (N·m)",
                    )
                )
        paths.append(
            series_figure(
                directory / f"errors_{slug(robot)}_joint{j + 1}.png",
                t,
                {n: e[:, j] for n, e in error_deg.items()},
                f"Position errors, joint {j + 1}: {robot}",
                "e (deg)",
            )
        )
    for name, values in theta.items():
        paths.append(
            theta_figure(directory / f"theta_{slug(robot)}_{slug(name)}.png", t, values, f"Θ(t) of {name}: {robot}")
        )
    return paths


def drift_figure(
    path: Path,
    minutes: FloatArray,
    curves: dict[str, dict[str, FloatArray]],
    title: str,
    log: frozenset[str] = frozenset(),
) -> Path:
    """Drift curves: for each quantity (a row) and joint (a column), one line per controller of
    its value per interval, against the intervals' midpoints in minutes. ``curves[controller]``
    maps a quantity's label to its (intervals, J) values; quantities in ``log`` get a log axis."""
    labels = list(dict.fromkeys(label for series in curves.values() for label in series))
    n_joints = next(iter(next(iter(curves.values())).values())).shape[1]
    fig, axes = plt.subplots(
        len(labels), n_joints, figsize=(4.6 * n_joints, 2.6 * len(labels)), squeeze=False, sharex=True
    )
    for k, (name, series) in enumerate(curves.items()):  # one colour per controller in every panel
        for r, label in enumerate(labels):
            if label not in series:
                continue
            for j in range(n_joints):
                values = series[label][:, j]
                axes[r, j].plot(minutes[: len(values)], values, ".-", linewidth=1.0, color=f"C{k % 10}", label=name)
    for r, label in enumerate(labels):
        for j in range(n_joints):
            ax = axes[r, j]
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
            if label in log:
                ax.set_yscale("log")
    for j in range(n_joints):
        axes[0, j].set_title(f"joint {j + 1}")
        axes[-1, j].set_xlabel("time (min)")
    axes[0, -1].legend(loc="upper right", fontsize=7)
    fig.suptitle(title, fontsize=10)
    return _save(fig, path)
