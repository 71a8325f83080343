"""Stability analysis of IT2 TSK fuzzy control loops (Chapter 3) with LMIs solved by cvxpy.

So far: the SISO A2-C0 loop of Sec. 3.3, with the thesis's conditions (3.85)–(3.87) and a
sound vertex certificate of the loop itself (:mod:`mrrsim.stability.siso`), a checker for a given
P, a DPP search over (m′, n′), the loop simulated from its rules and a falsification check
(:mod:`mrrsim.stability.siso_sim`); the MIMO loop of Sec. 3.4 with the thesis's reduced set H_t
and the sound vertex set of all G_ijl, discrete (3.118) and continuous (3.137)
(:mod:`mrrsim.stability.mimo`).
"""

from mrrsim.stability.lmi import Certificate, Lmi, LmiProblem, check, solve
from mrrsim.stability.siso import (
    SisoLoop,
    TuningSearch,
    closed_loop,
    thesis_closed_loop,
    thesis_lmis,
    vertex_lmis,
)

__all__ = [
    "Certificate",
    "Lmi",
    "LmiProblem",
    "SisoLoop",
    "TuningSearch",
    "check",
    "closed_loop",
    "solve",
    "thesis_closed_loop",
    "thesis_lmis",
    "vertex_lmis",
]
