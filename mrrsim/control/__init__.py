"""Controllers: references, rate estimates, and batch-first PD / T1 / IT2 TSK control laws.

Pure numerics: nothing here knows MuJoCo, so a controller runs the same in the simulator and
on a robot (see :class:`TrackingController`).
"""

from mrrsim.control.laws import PD, ControlLaw, FixedFuzzy, FuzzyPDGroup, VaryingFuzzy
from mrrsim.control.rate import RateEstimator
from mrrsim.control.reference import MultiSine, PointToPoint, Reference, sine
from mrrsim.control.tracking import TrackingController

__all__ = [
    "PD",
    "ControlLaw",
    "FixedFuzzy",
    "FuzzyPDGroup",
    "MultiSine",
    "PointToPoint",
    "RateEstimator",
    "Reference",
    "TrackingController",
    "VaryingFuzzy",
    "sine",
]
