"""results.json: every run's metrics and PIm, the window, the baseline and provenance."""

from __future__ import annotations

from typing import Any

from mrrsim.analysis import pim
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.suite import RunResult
from mrrsim.record import provenance


def results_document(config: ExperimentConfig, results: list[RunResult], complete: bool = True) -> dict[str, Any]:
    baselines = {r.robot: r.metrics for r in results if r.controller == config.baseline and r.metrics is not None}
    runs = []
    for r in results:
        entry: dict[str, Any] = {"robot": r.robot, "controller": r.controller, "failed": r.failure is not None}
        if r.failure is not None:
            entry["failure"] = r.failure
        if r.metrics is not None:
            entry.update(r.metrics.as_dict())
            base = baselines.get(r.robot)
            if base is not None and r.controller != config.baseline:
                entry["pim_percent"] = pim(base.mse_deg2, r.metrics.mse_deg2).tolist()
        runs.append(entry)
    return {
        "name": config.name,
        "complete": complete,
        "window_s": [config.window.start, config.window.end],
        "baseline": config.baseline,
        "units": {"mse": "deg^2", "error": "deg", "torque": "N*m (joint side)"},
        "provenance": provenance(config.seed),
        "runs": runs,
    }
