"""The thesis's figures for a run, as PNG files (matplotlib, no display needed).

- Figs. 4.5–4.8 and 4.10–4.13: control effort τ of PD against the T1 controllers, and of PD
  against the IT2 controllers, per joint and configuration (``effort_<robot>_joint<j>_<group>.png``),
  with the compensator's part u_e of each controller that has one;
- Appendix B: the position errors of all controllers, per joint, and below them each one's
  error minus the baseline's, where curves that overlie at the 60 s scale come apart
  (``errors_<robot>_joint<j>.png``);
- the drift Θ(t) − Θ(0) of the adapted consequent parameters of each varying-parameter
  controller (``theta_<robot>_<controller>.png``);
- for a run of more than one metrics interval, drift curves: MSE, RMS torque and max |Θ − Θ₀|
  per interval (``drift_<robot>.png``).

The functions take plain arrays (time, and one series per controller), so that the same
drawing serves traces in memory and, later, traces read back from recordings.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; never open a window

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from mrrsim.plots import legend_outside, save, series_figure  # noqa: E402
from mrrsim.record.results import slug  # noqa: E402

FloatArray = NDArray[np.float64]


def theta_figure(path: Path, t: FloatArray, theta: FloatArray, title: str, also: Sequence[str] = ()) -> Path:
    """Θ(t) − Θ(0) per joint, the drift of the 2M consequent parameters [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂]
    (4.27) from their first recorded values, shape (T, J, 2M): rule i in colour i, aⁱ₁ solid and
    aⁱ₂ dashed, so that the 18 curves are told apart."""
    n_joints, size = theta.shape[1], theta.shape[2]
    drift = theta - theta[:1]
    fig, axes = plt.subplots(n_joints, 1, figsize=(9, 2.8 * n_joints), squeeze=False, sharex=True)
    for j, ax in enumerate(axes[:, 0]):
        for p in range(size):
            rule, which = p % (size // 2) + 1, 1 + p // (size // 2)
            style = "-" if which == 1 else "--"
            ax.plot(
                t[: len(theta)],
                drift[:, j, p],
                style,
                linewidth=0.8,
                color=f"C{(rule - 1) % 10}",
                label=f"a{rule}_{which}",
            )
        ax.set_ylabel(f"joint {j + 1}: Θ − Θ(0)")
        ax.grid(True, alpha=0.3)
    axes[0, 0].set_title(title)
    legend_outside(axes[0, 0], ncol=2)
    axes[-1, 0].set_xlabel("time (s)")
    return save(fig, path, also)


def write_figures(
    directory: Path,
    robot: str,
    t: FloatArray,
    torque: dict[str, FloatArray],
    error_deg: dict[str, FloatArray],
    effort_groups: dict[str, list[str]],
    baseline: str,
    theta: dict[str, FloatArray],
    also: Sequence[str] = (),
    compensation: dict[str, FloatArray] | None = None,
) -> list[Path]:
    """All figures of one robot. ``torque`` and ``error_deg`` map controller names to (T, J)
    arrays; ``effort_groups`` maps ``"T1"``/``"IT2"`` to controller names; ``theta`` maps the varying
    controllers to their (T, J, 2M) parameters; ``compensation`` the controllers with a
    compensator to their u_e (T, J), drawn in the effort figures beside their τ."""
    paths = []
    compensation = compensation or {}
    n_joints = next(iter(torque.values())).shape[1]
    for j in range(n_joints):
        for group, names in effort_groups.items():
            shown = {n: torque[n][:, j] for n in [baseline, *names] if n in torque}
            shown |= {f"{n}: u_e": compensation[n][:, j] for n in [baseline, *names] if n in compensation}
            if len(shown) > 1:
                paths.append(
                    series_figure(
                        directory / f"effort_{slug(robot)}_joint{j + 1}_{group.lower()}.png",
                        t,
                        shown,
                        f"Control effort of {baseline} and {group} controllers, joint {j + 1}: {robot}",
                        "τ (N·m)",
                        also=also,
                    )
                )
        paths.append(
            series_figure(
                directory / f"errors_{slug(robot)}_joint{j + 1}.png",
                t,
                {n: e[:, j] for n, e in error_deg.items()},
                f"Position errors, joint {j + 1}: {robot}",
                "e (deg)",
                difference_from=baseline,
                also=also,
            )
        )
    for name, values in theta.items():
        paths.append(
            theta_figure(
                directory / f"theta_{slug(robot)}_{slug(name)}.png", t, values, f"Θ(t) − Θ(0) of {name}: {robot}", also
            )
        )
    return paths


def drift_figure(
    path: Path,
    minutes: FloatArray,
    curves: dict[str, dict[str, FloatArray]],
    title: str,
    log: frozenset[str] = frozenset(),
    also: Sequence[str] = (),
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
    legend_outside(axes[0, -1])
    fig.suptitle(title, fontsize=10)
    return save(fig, path, also)
