"""Experiments: an ExperimentConfig turned into runs, simulated, and measured."""

from mrrsim.experiment.suite import RunResult, run_suite

__all__ = ["RunResult", "run_suite"]
