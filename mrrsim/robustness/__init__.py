"""Robustness of T1 and IT2 TSK fuzzy systems to input deviations (Chapter 5).

The first-order sensitivity (5.19)–(5.23) and its second-order extension (Appendix C.2,
derived again), the maximum allowable deviations as linear programs (5.24)–(5.26), the
robustness index (5.27), the deviation bound (5.39)–(5.42) and the indices EPI (5.47) and RPI
(5.48); the design procedure of Sec. 5.4 (:mod:`mrrsim.robustness.design`), the identification
plants of Examples 4–5 (:mod:`mrrsim.robustness.plants`) and Examples 1–5 as configs with the
thesis's tables beside ours (:mod:`mrrsim.robustness.examples`).
"""

from mrrsim.robustness.allowable import (
    Allowances,
    allowable_deviations,
    deviation_bound,
    epi,
    point_allowance,
    robustness_index,
    rpi,
)
from mrrsim.robustness.sensitivity import deviation, hessian, second_order_deviation, sensitivities

__all__ = [
    "Allowances",
    "allowable_deviations",
    "deviation",
    "deviation_bound",
    "epi",
    "hessian",
    "point_allowance",
    "robustness_index",
    "rpi",
    "second_order_deviation",
    "sensitivities",
]
