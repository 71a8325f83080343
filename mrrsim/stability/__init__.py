"""Stability analysis of IT2 TSK fuzzy control loops (Chapter 3) with LMIs solved by cvxpy.

The SISO A2-C0 loop of Sec. 3.3, with the thesis's conditions (3.85)–(3.87) and a sound vertex
certificate of the loop itself (:mod:`mrrsim.stability.siso`), a checker for a given P and a DPP
search over (m′, n′); the MIMO loops of Sec. 3.4 with the thesis's reduced set H_t and the sound
vertex set of all G_ijl (:mod:`mrrsim.stability.mimo`); the certificate families that use the
membership functions (:mod:`mrrsim.stability.families`: Pólya over the whole simplex or over the
weights the sets reach, regional, bounds on the weight products); and the worked cases a–d that
``mrrsim stability`` runs (:mod:`mrrsim.stability.cases`). The package exports the LMI core and the
SISO loop; the cases and families are reached through their configs and registries.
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
