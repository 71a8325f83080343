"""
A small tuning study
====================

``mrrsim tune`` tunes several controllers of one experiment with equal budgets, in closed loop,
under Sec. 4.4.1's comparable-effort rule, then compares them on conditions they were not tuned
on. Here a small one: PD and IT2 fixed on the parallel robot, 10 s runs at 0.01° of encoder
noise, 25 evaluations each (the hand-tuned start and four CMA-ES generations of six), each
candidate's RMS torque held within 1.05× the hand-tuned PD's on every joint. The shipped study,
``configs/tune/paper.yaml``, is the same with the five controllers of Sec. 4.4, both robots,
60 s runs and 300 evaluations. Both start from the hand-tuned suite (``configs/paper_handtuned.yaml``,
the invented robot).
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import yaml

from mrrsim.resources import configs_dir
from mrrsim.tune import run_tune

study = {
    "name": "small",
    "base": str(configs_dir() / "paper_handtuned.yaml"),
    "set": {"robots": ["parallel"], "sim.duration": 10.0},
    "controllers": [
        {"name": "PD", "space": [
            {"key": "tuning.kp", "low": 30, "high": 3000, "scale": "log"},
            {"key": "tuning.kd", "low": 2, "high": 60, "scale": "log"},
        ]},
        {"name": "IT2 fixed", "space": [
            {"key": "tuning.kp", "low": 30, "high": 3000, "scale": "log"},
            {"key": "tuning.kd", "low": 2, "high": 60, "scale": "log"},
            {"key": "tuning.m", "low": 0.05, "high": 0.95},
        ]},
    ],
    "objective": {"metric": "mse_deg2", "reduce": "sum"},
    "effort": {"ratio": 1.05},
    "budget": 25,
    "sampler": {"kind": "cmaes", "seed": 0, "population": 6},
    "training": {"seeds": [1], "conditions": [{"name": "noisy", "set": {"sensor.noise_std_deg": 0.01}}]},
    "held_out": {"seeds": [101], "conditions": [
        {"name": "payload-6kg", "set": {"sensor.noise_std_deg": 0.01, "robots.*.modules.payload.params.mass": 6.0}},
    ]},
}  # fmt: skip
directory = Path(tempfile.mkdtemp())
(directory / "small.yaml").write_text(yaml.safe_dump(study, sort_keys=False))
outcome = run_tune(directory / "small.yaml", out=directory / "out", progress=False)

# %%
# Each study's best feasible candidate against its hand-tuned start (Σ MSE over the joints, deg²).
# A short noisy window: a sketch of the method, not a result.

print(outcome.fairness)
for summary in outcome.summaries:
    best = {key: round(value, 3) for key, value in summary.best_params.items()}
    print(f"{summary.label:>16}: start {summary.start_objective:.4f}, best {summary.best_objective:.4f} "
          f"(evaluation {summary.best_number}, {summary.feasible} of {summary.evaluations} feasible) at {best}")

# %%
# Convergence: the best feasible objective so far, per evaluation.

fig, ax = plt.subplots(figsize=(7, 3.5))
for summary in outcome.summaries:
    values = [value if feasible else np.nan for value, feasible in summary.history]
    ax.plot(np.arange(1, len(values) + 1), np.fmin.accumulate(np.nan_to_num(values, nan=np.inf)), label=summary.label)
ax.set(xlabel="evaluation", ylabel="best Σ MSE (deg²)", yscale="log")
ax.legend()
fig.tight_layout()
plt.show()

# %%
# ``summary.md`` holds the held-out comparison, tuned and hand-tuned, with the thesis's MSE beside it.

print((outcome.directory / "summary.md").read_text()[:1500])
