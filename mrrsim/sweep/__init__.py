"""Parameter sweeps and Monte-Carlo studies over experiment configs: points from axes
(:mod:`~mrrsim.sweep.points`), lock-step batches on an Executor (:mod:`~mrrsim.sweep.execute`),
a resumable store, tables and figures; ``mrrsim sweep`` (:mod:`~mrrsim.sweep.run`)."""

from mrrsim.sweep.points import Point, points
from mrrsim.sweep.run import SweepOutcome, run_sweep

__all__ = ["Point", "SweepOutcome", "points", "run_sweep"]
