"""
The paper's IT2 varying controller on one robot
===============================================

Sec. 4.4's experiment for one cell of Table 4.3: the parallel configuration, the 90° sine at
0.05 Hz (4.51) for 60 s, under the PD baseline and the PD + IT2 TSK controller whose consequents
adapt, (4.7) with the gradient reading of (4.50). The config is the main job's
(``configs/paper.yaml``: the thesis's robot, calibrated to its PD column, under the thesis's
protocol), cut to one robot and one controller; the baseline always runs, since PIm is measured
against it.
"""

import matplotlib.pyplot as plt
import numpy as np

from mrrsim.analysis import pim
from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir

config = load_experiment(configs_dir() / "paper.yaml", robots=["parallel"], controllers=["IT2 varying"])
results = run_suite(config, progress=False)

# %%
# MSE per joint in deg² (PIm in % against PD), as Table 4.3 prints them; the thesis's own values
# for this robot are 1.2478 / 0.3323 (PD) and 0.5124 / 0.1724 (IT2 varying).

baseline = results[0].metrics.mse_deg2
for result in results:
    mse, improvement = result.metrics.mse_deg2, pim(baseline, result.metrics.mse_deg2)
    cells = ", ".join(f"{value:.4f} ({percent:.1f})" for value, percent in zip(mse, improvement))
    print(f"{result.controller:>12}: {cells}")

# %%
# The tracking error e = q_d − q and the applied torque τ of each joint. The fuzzy term acts as
# extra gain on small errors, which is where the MSE is made.

fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
for result in results:
    trace = result.trace
    for joint in range(2):
        axes[0, joint].plot(trace.t, np.degrees(trace.e[:, joint]), lw=0.8, label=result.controller)
        axes[1, joint].plot(trace.t, trace.tau[:, joint], lw=0.8, label=result.controller)
for joint in range(2):
    axes[0, joint].set_title(f"joint {joint + 1}")
    axes[1, joint].set_xlabel("t (s)")
axes[0, 0].set_ylabel("e (deg)")
axes[1, 0].set_ylabel("τ (N·m)")
axes[0, 1].legend(loc="upper right")
fig.tight_layout()
plt.show()
