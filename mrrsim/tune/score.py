"""A candidate's score from its training runs: the objective, the effort constraint's violation,
and the single value told to the sampler.

Optuna's CMA-ES sampler takes no constraints, so every sampler is told one number (a static
penalty, ranked as CMA-ES ranks): a feasible candidate's objective; for one that breaks the
effort constraint, ``PENALTY`` × (1 + its total relative excess); for one whose run failed or
whose config is invalid, ``FAILED``. The loop's q limit (175° by default) keeps every feasible
objective far below ``PENALTY``, so every feasible candidate ranks above every infeasible one,
and infeasible ones rank by how far they miss. Only a feasible candidate is ever reported best.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from mrrsim.config.tune import EffortConstraint, Objective

PENALTY = 1e9
FAILED = 1e12

Limits = dict[str, np.ndarray]
"""Per robot, each joint's largest allowed RMS torque in one training run, N·m."""


@dataclasses.dataclass(frozen=True)
class Score:
    objective: float | None
    """The mean over the training runs of the reduced metric; None if a run failed."""
    violation: float
    """Σ over runs, robots and joints of max(0, RMS torque / limit − 1)."""
    failure: str | None = None

    @property
    def feasible(self) -> bool:
        return self.failure is None and self.violation == 0.0

    @property
    def value(self) -> float:
        """What the sampler is told."""
        if self.failure is not None:
            return FAILED
        return self.objective if self.violation == 0.0 else PENALTY * (1.0 + self.violation)


def failed(reason: str) -> Score:
    return Score(None, 0.0, reason)


def record_failure(record: dict[str, Any] | None) -> str | None:
    """Why a point's record has no usable runs (the point store marks a record failed if any run
    failed), or None."""
    if record is None:
        return "not evaluated"
    if record["status"] != "done" or not record["runs"]:
        return record.get("failure") or "no runs"
    return None


def effort_limits(effort: EffortConstraint | None, baseline: dict[str, Any] | None) -> Limits:
    """One training run's limits from the baseline's record of the same run (ratio), or the cap;
    none (empty) without an effort constraint."""
    if effort is None:
        return {}
    problem = record_failure(baseline)
    if problem is not None:
        raise ValueError(f"the baseline's training run failed, so it cannot set the effort limit: {problem}")
    runs = {r["robot"]: np.asarray(r["rms_torque_nm"], dtype=float) for r in baseline["runs"]}
    if effort.ratio is not None:
        return {robot: effort.ratio * rms for robot, rms in runs.items()}
    return {robot: np.full_like(rms, effort.absolute_nm) for robot, rms in runs.items()}


def target_distances(record: dict[str, Any], objective: Objective, signed: bool = False) -> np.ndarray:
    """Per target, |log(metric / target)| of the record's robot and joint (``signed``: the log
    itself; a metric of 0 is 1e-300)."""
    runs = {r["robot"]: r for r in record["runs"]}
    out = []
    for target in objective.targets:
        if target.robot not in runs:
            raise ValueError(f"objective target {target.label}: no run of robot {target.robot!r} (robots: {sorted(runs)})")
        values = runs[target.robot][objective.metric]
        if target.joint > len(values):
            raise ValueError(f"objective target {target.label}: robot {target.robot!r} has {len(values)} joints")
        out.append(np.log(max(float(values[target.joint - 1]), 1e-300) / target.value))
    return np.asarray(out) if signed else np.abs(out)


def run_value(record: dict[str, Any], objective: Objective) -> float:
    """One run's metric over its robots × joints, reduced; with targets, their distances reduced."""
    if objective.targets is not None:
        values = target_distances(record, objective)
    else:
        values = np.concatenate([np.asarray(r[objective.metric], dtype=float) for r in record["runs"]])
    if objective.reduce == "rms":
        return float(np.sqrt(np.mean(values**2)))
    return float(values.sum() if objective.reduce == "sum" else values.max())


def score(records: list[dict[str, Any] | None], limits: list[Limits], objective: Objective) -> Score:
    """A candidate's score from its training runs' records, in the order of ``limits``."""
    for record in records:
        problem = record_failure(record)
        if problem is not None:
            return failed(problem)
    violation = 0.0
    for record, limit in zip(records, limits):
        for run in record["runs"] if limit else []:
            excess = np.asarray(run["rms_torque_nm"], dtype=float) / limit[run["robot"]] - 1.0
            violation += float(np.clip(excess, 0.0, None).sum())
    return Score(float(np.mean([run_value(r, objective) for r in records])), violation)
