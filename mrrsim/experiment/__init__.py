"""Experiments: an ExperimentConfig turned into runs, simulated, measured and written.

:func:`run` is the one entry point (``mrrsim run`` calls it); :func:`run_suite` simulates and
measures without writing anything.
"""

from mrrsim.experiment.runner import Outcome, run
from mrrsim.experiment.suite import RunResult, run_suite

__all__ = ["Outcome", "RunResult", "run", "run_suite"]
