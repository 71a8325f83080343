"""The fit's figure: measured against replayed joint angles, with the robot's values and fitted."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mrrsim.plots import legend_outside, plt, save


def fit_figure(result, path: Path) -> Path:
    """One panel per joint (of the first recording): measured q, and q replayed open loop with the
    robot's values (before) and the fitted ones (after), degrees."""
    log = result.logs[0]
    t = log.t[1:]
    fig, axes = plt.subplots(len(result.labels), 1, figsize=(9, 2.8 * len(result.labels)), squeeze=False, sharex=True)
    for k, label in enumerate(result.labels):
        ax = axes[k, 0]
        ax.plot(t, np.degrees(log.q[1:, k]), color="black", linewidth=1.6, label="measured")
        ax.plot(t, np.degrees(result.replay_before[0][:, k]), color="C3", linewidth=1.0, label="before (robot's values)")
        ax.plot(t, np.degrees(result.replay_after[0][:, k]), color="C0", linewidth=1.0, linestyle="--", label="after (fitted)")
        ax.set_ylabel(f"{label} q (deg)")
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    axes[0, 0].set_title(f"{log.source}: open-loop replay of the logged torques")
    axes[-1, 0].set_xlabel("time (s)")
    return save(fig, Path(path))
