"""Equal-budget closed-loop tuning with Optuna and a held-out comparison: the search space on a
controller's entry and the experiment (:mod:`~mrrsim.tune.space`), the score
(:mod:`~mrrsim.tune.score`), one study per controller in generations (:mod:`~mrrsim.tune.study`),
the outputs (:mod:`~mrrsim.tune.report`), the evaluation engine that tuning and calibration share
(:mod:`~mrrsim.tune.engine`: the resolved setup, the stored evaluations, the studies and their
generations); ``mrrsim tune`` (:mod:`~mrrsim.tune.run`) and ``mrrsim calibrate``
(:mod:`~mrrsim.tune.calibrate`, its plants :mod:`~mrrsim.tune.plants`, its report and its
protocol :mod:`~mrrsim.tune.protocol`)."""

from mrrsim.tune.calibrate import CalibrationOutcome, load_calibrate, run_calibrate
from mrrsim.tune.run import TuneOutcome, load_tune, run_tune

__all__ = ["CalibrationOutcome", "TuneOutcome", "load_calibrate", "load_tune", "run_calibrate", "run_tune"]
