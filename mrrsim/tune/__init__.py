"""Equal-budget closed-loop tuning with Optuna and a held-out comparison: the search space on a
controller's entry (:mod:`~mrrsim.tune.space`), the score (:mod:`~mrrsim.tune.score`), one study
per controller in generations (:mod:`~mrrsim.tune.study`), the outputs
(:mod:`~mrrsim.tune.report`); ``mrrsim tune`` (:mod:`~mrrsim.tune.run`)."""

from mrrsim.tune.run import TuneOutcome, load_tune, run_tune

__all__ = ["TuneOutcome", "load_tune", "run_tune"]
