"""Type-1 and interval type-2 TSK fuzzy systems: pure, batch-first functions on arrays.

Membership functions and IT2 sets, t-norms, rule bases with firing intervals (2.18)–(2.19),
the inference engines of Chapters 2–3 (exact KM, EKM, EIASC, the Wu–Mendel bounds, TSK1–TSK5,
Nie–Tan, the T1 weighted average), and :class:`FuzzySystem` tying them together.
"""

from mrrsim.fuzzy.closed_form import nie_tan, normalised_firing, tsk1, tsk2, tsk3, tsk4, tsk5, weighted_average
from mrrsim.fuzzy.coverage import CoverageError
from mrrsim.fuzzy.engines import ENGINES, Engine, resolve_engine
from mrrsim.fuzzy.interval_sets import IntervalSet, gaussian_uncertain_mean, gaussian_uncertain_std
from mrrsim.fuzzy.macvicar_whelan import macvicar_whelan_rule_base
from mrrsim.fuzzy.membership import (
    Gaussian,
    GaussianFarthestMean,
    GaussianPlateau,
    GeneralizedBell,
    MembershipFunction,
    SectorWeight,
    Trapezoidal,
    VShape,
    triangular,
)
from mrrsim.fuzzy.rules import LinearConsequents, RuleBase
from mrrsim.fuzzy.system import FuzzySystem, Inference
from mrrsim.fuzzy.tnorm import TNORMS
from mrrsim.fuzzy.type_reduction import TypeReduced, eiasc, enhanced_karnik_mendel, karnik_mendel
from mrrsim.fuzzy.wu_mendel import UncertaintyBounds, wu_mendel, wu_mendel_weights

__all__ = [
    "CoverageError",
    "ENGINES",
    "Engine",
    "FuzzySystem",
    "Gaussian",
    "GaussianFarthestMean",
    "GaussianPlateau",
    "GeneralizedBell",
    "Inference",
    "IntervalSet",
    "LinearConsequents",
    "MembershipFunction",
    "RuleBase",
    "TNORMS",
    "SectorWeight",
    "Trapezoidal",
    "VShape",
    "TypeReduced",
    "UncertaintyBounds",
    "eiasc",
    "enhanced_karnik_mendel",
    "gaussian_uncertain_mean",
    "gaussian_uncertain_std",
    "karnik_mendel",
    "macvicar_whelan_rule_base",
    "nie_tan",
    "normalised_firing",
    "resolve_engine",
    "triangular",
    "tsk1",
    "tsk2",
    "tsk3",
    "tsk4",
    "tsk5",
    "weighted_average",
    "wu_mendel",
    "wu_mendel_weights",
]
