"""
A robot built from modules
==========================

mrrsim assembles a robot from module MJCF files (base, joint with motor and harmonic drive, link,
payload) with ``dm_control.mjcf``, from a description that lists the modules and how each is
mounted. Here: a three-joint arm whose second joint is turned horizontal, so that gravity loads it
and the last joint, with a long first link, a stiffer gear on joint 2 and a 3 kg payload. It runs
the paper's reference under PD and IT2 fixed. The shipped robots are the same kind of description
in YAML (``configs/robots/``).
"""

import matplotlib.pyplot as plt
import mujoco
import numpy as np

from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotDescription, build, parameter_table

description = {
    "name": "my_arm",
    "modules": [
        {"name": "base", "module": "base"},
        {"name": "joint1", "module": "joint"},
        {"name": "link1", "module": "link", "params": {"length": 0.5, "mass": 1.4}},
        {"name": "joint2", "module": "joint", "mount": {"euler_deg": [-90, 0, 0]}, "params": {"gear_ratio": 160}},
        {"name": "link2", "module": "link", "params": {"length": 0.3}},
        {"name": "joint3", "module": "joint"},
        {"name": "link3", "module": "link", "params": {"length": 0.15, "mass": 0.5}},
        {"name": "payload", "module": "payload", "params": {"mass": 3.0}},
    ],
}
robot = RobotDescription.model_validate(description)
model, xml = build(robot)
print(f"{model.njnt} joints, {model.nbody - 1} bodies, {len(xml) / 1024:.1f} KiB of MJCF")
for instance, kind, parameter, value, unit in parameter_table(robot):
    if instance in ("joint2", "payload"):
        print(f"  {instance:>8} {parameter:>14} = {value:g} {unit}")

# %%
# The arm at q = 0, from MuJoCo's forward kinematics: the base, the joints (their axes in red)
# and the payload.

data = mujoco.MjData(model)
mujoco.mj_forward(model, data)
ax = plt.figure(figsize=(5, 5)).add_subplot(projection="3d")
points = np.vstack([data.xpos[1], data.xanchor, data.xpos[-1]])
ax.plot(*points.T, "o-", color="tab:blue")
for j in range(model.njnt):
    anchor, axis = data.xanchor[j], data.xaxis[j]
    ax.quiver(*anchor, *(0.15 * axis), color="tab:red")
ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
ax.set_box_aspect(np.ptp(points, axis=0) + 0.2)

# %%
# The robot runs like a shipped one: an experiment's ``robots:`` takes the description inline
# (or a YAML, MJCF or URDF file). PD and the IT2 fixed controller of the hand-tuned suite
# (``configs/paper_handtuned.yaml``, whose gains were chosen for a robot of these modules), 20 s of
# the 90° sine.

config = load_experiment(
    configs_dir() / "paper_handtuned.yaml",
    [f"robots=[{description}]", "sim.duration=20"],
    controllers=["IT2 fixed"],
)
results = run_suite(config, progress=False)
fig, axes = plt.subplots(1, 3, figsize=(13, 3.5), sharex=True)
for r in results:
    print(f"{r.controller:>9}: MSE {np.round(r.metrics.mse_deg2, 4)} deg², RMS τ {np.round(r.metrics.rms_torque, 2)} N·m")
    for j, ax in enumerate(axes):
        ax.plot(r.trace.t, np.degrees(r.trace.e[:, j]), lw=0.8, label=r.controller)
        ax.set(title=f"joint {j + 1}", xlabel="t (s)")
axes[0].set_ylabel("e (deg)")
axes[-1].legend()
fig.tight_layout()
plt.show()
