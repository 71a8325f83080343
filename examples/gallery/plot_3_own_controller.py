"""
A controller of your own, against PD
====================================

A new controller type is a config model, a builder and one registration line, here all in this
file (:doc:`../writing-a-controller` gives the contract in full). The law is a PD plus a
sliding-mode term on s = ė + λe smoothed by a tanh (mrrsim's own ``sliding_mode`` uses a saturated
boundary layer; this one is the user's, under a name of its own):

    τ = Kp·e + Kd·ė + K_s·tanh(s/φ)

per joint, in N·m, with e = q_d − q (rad). Kp and Kd come from the experiment's shared
``tuning`` block, as Sec. 4.4.1's rule asks of every controller; K_s, λ and φ are the type's own
keys. Saved as a file, the same code is a plugin: ``plugins: [tanh_smc.py]`` in a config, or
``--plugin tanh_smc.py`` on the command line.
"""

from typing import Literal, Sequence

import matplotlib.pyplot as plt
import numpy as np
from pydantic import Field

from mrrsim.analysis import pim
from mrrsim.config import load_experiment
from mrrsim.control import ControlLaw, ControllerConfig, ControllerRow, register_controller
from mrrsim.control.schema import per_joint
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir


class SlidingModeController(ControllerConfig):
    """PD + K_s·tanh(s/φ), s = ė + λe: the tuning block's Kp and Kd, and a switching term of its own."""

    type: Literal["tanh_smc"]
    switching_gain: float = Field(gt=0, description="K_s, N·m")
    slope: float = Field(5.0, gt=0, description="λ of s = ė + λe, 1/s")
    boundary_layer_deg_s: float = Field(2.0, gt=0, description="φ, the boundary layer's half-width on s, deg/s")


class SlidingModeLaw(ControlLaw):
    """The law of several rows at once: every gain of shape (rows, J)."""

    def __init__(self, kp: np.ndarray, kd: np.ndarray, switching: np.ndarray, slope: np.ndarray, layer: np.ndarray):
        self.kp, self.kd, self.switching, self.slope, self.layer = kp, kd, switching, slope, layer

    def reset(self, batch: int, n_joints: int) -> None:
        """Stateless: nothing to reset."""

    def __call__(self, e: np.ndarray, e_dot: np.ndarray, dt: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """τ (rows, J) in N·m from e (rad) and ė (rad/s), with the law's parts."""
        u_pd = self.kp * e + self.kd * e_dot
        u_s = self.switching * np.tanh((e_dot + self.slope * e) / self.layer)
        return u_pd + u_s, {"u_pd": u_pd, "u_s": u_s}


def build(rows: Sequence[ControllerRow], n_joints: int) -> SlidingModeLaw:
    """One law for the rows that stack: row b is ``rows[b]``."""

    def each(value_of) -> np.ndarray:
        return np.array([np.broadcast_to(value_of(config, tuning), n_joints) for config, tuning in rows], dtype=float)

    return SlidingModeLaw(
        each(lambda c, t: per_joint(t.kp, n_joints, c.tuning_key("kp"))),
        each(lambda c, t: per_joint(t.kd, n_joints, c.tuning_key("kd"))),
        each(lambda c, t: c.switching_gain),
        each(lambda c, t: c.slope),
        each(lambda c, t: np.radians(c.boundary_layer_deg_s)),
    )


register_controller("tanh_smc", SlidingModeController, build, stack_key=lambda row: ())

# %%
# The hand-tuned suite's robots, reference and shared tuning (``configs/paper_handtuned.yaml``: the
# invented robot, Kp = 150, Kd = 15), with PD against the new type at two switching gains, for 20 s.

controllers = "[{name: PD, type: pd}, {name: SMC 2, type: tanh_smc, switching_gain: 2}, {name: SMC 8, type: tanh_smc, switching_gain: 8}]"
config = load_experiment(configs_dir() / "paper_handtuned.yaml", [f"controllers={controllers}", "sim.duration=20"])
results = run_suite(config, progress=False)

baseline = {r.robot: r.metrics.mse_deg2 for r in results if r.controller == "PD"}
for r in results:
    cells = ", ".join(f"{m:.4f} ({p:.1f} %)" for m, p in zip(r.metrics.mse_deg2, pim(baseline[r.robot], r.metrics.mse_deg2)))
    print(f"{r.robot:>13} {r.controller:>6}: MSE {cells}; RMS τ {np.round(r.metrics.rms_torque, 2)} N·m")

# %%
# The switching term buys accuracy with effort, which Sec. 4.4.1's comparable-effort rule would
# hold against it: a fair comparison tunes it under that rule (``mrrsim tune``).

fig, axes = plt.subplots(1, 2, figsize=(12, 3.5), sharey=True)
for ax, robot in zip(axes, ("parallel", "perpendicular")):
    for r in (r for r in results if r.robot == robot):
        ax.plot(r.trace.t, np.degrees(r.trace.e[:, 1]), lw=0.8, label=r.controller)
    ax.set_title(f"{robot}, joint 2")
    ax.set_xlabel("t (s)")
axes[0].set_ylabel("e (deg)")
axes[1].legend()
fig.tight_layout()
plt.show()
