"""The 9-rule MacVicar-Whelan rule base of Sec. 4.2: Table 4.1's rules, Table 4.2's consequents.

Inputs are the normalised error and error rate, x = [e_n, ė_n] ∈ [-1, 1]². Rule i reads
"If e_n is F̃ⁱ₁ and ė_n is F̃ⁱ₂ then uⁱ = aⁱ₁e_n + aⁱ₂ė_n" (4.1), numbered as in Sec. 4.2.3:
rules 1–3 have e NB with ė NB, ZE, PB; rules 4–6 e ZE; rules 7–9 e PB.

Membership functions: the thesis shows them only in Fig. 4.1. The values chosen here are
those of a standard three-term partition of [-1, 1]:

- T1: NB is a left shoulder falling from 1 at -1 to 0 at 0; ZE a triangle (-1, 0, 1); PB
  mirrors NB. They sum to 1 on [-1, 1].
- IT2: the same shapes with a footprint of ±``FOU_HALF_WIDTH`` = 0.2 on every foot: the upper
  MF has its feet 0.2 further out, the lower MF 0.2 further in, both of height 1. The T1
  functions lie inside the footprint ("comparable parameters to their T1 counterparts",
  Sec. 4.2.2), and every point of [-1, 1] fires at least one lower MF, so the lower firing
  strengths never all vanish on the normalised domain.
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.interval_sets import IntervalSet
from mrrsim.fuzzy.membership import Trapezoidal, triangular
from mrrsim.fuzzy.rules import FuzzySet, LinearConsequents, RuleBase

TERM_NAMES = ("NB", "ZE", "PB")
FOU_HALF_WIDTH = 0.2

#: Table 4.2: aⁱ₁ (weight of e_n) and aⁱ₂ (weight of ė_n), rules 1..9.
A1 = (0.1, 1.0, 0.5, 0.5, 0.3, 0.2, 0.9, 1.0, 0.8)
A2 = (0.9, 0.01, 0.5, 1.0, 0.9, 1.0, 0.9, 0.0, 0.2)

#: Rule i's (e_n term, ė_n term), as indices into TERM_NAMES.
ANTECEDENTS = tuple((i // 3, i % 3) for i in range(9))


def t1_terms() -> tuple[Trapezoidal, Trapezoidal, Trapezoidal]:
    """NB, ZE, PB as T1 sets on the normalised universe."""
    inf = np.inf
    return Trapezoidal(-inf, -inf, -1.0, 0.0), triangular(-1.0, 0.0, 1.0), Trapezoidal(0.0, 1.0, inf, inf)


def it2_terms(fou: float = FOU_HALF_WIDTH) -> tuple[IntervalSet, IntervalSet, IntervalSet]:
    """NB, ZE, PB as IT2 sets whose feet are blurred by ±``fou``."""
    if not 0 < fou < 0.5:
        raise ValueError(f"FOU half-width must lie in (0, 0.5), got {fou}")
    inf = np.inf
    return (
        IntervalSet(Trapezoidal(-inf, -inf, -1.0, -fou), Trapezoidal(-inf, -inf, -1.0 + fou, fou)),
        IntervalSet(triangular(-1.0 + fou, 0.0, 1.0 - fou), triangular(-1.0 - fou, 0.0, 1.0 + fou)),
        IntervalSet(Trapezoidal(fou, 1.0, inf, inf), Trapezoidal(-fou, 1.0 - fou, inf, inf)),
    )


def macvicar_whelan_rule_base(
    kind: Literal["it2", "t1"] = "it2",
    tnorm: str = "product",
    fou: float = FOU_HALF_WIDTH,
    a1: ArrayLike = A1,
    a2: ArrayLike = A2,
    terms: Sequence[Sequence[FuzzySet]] | None = None,
) -> RuleBase:
    """The 9-rule base over x = [e_n, ė_n] with first-order consequents uⁱ = aⁱ₁e_n + aⁱ₂ė_n (4.1),
    Table 4.2's by default. ``terms`` gives each input's NB, ZE, PB sets; by default the
    partition above, of ``kind`` with footprint half-width ``fou`` (ignored for T1).

    Parameters
    ----------
    kind
        ``"it2"`` or ``"t1"`` sets.
    tnorm
        ``"product"`` or ``"minimum"``.
    fou
        The footprint's half-width of the IT2 sets (ignored for T1).
    a1, a2
        The consequents' coefficients of e_n and ė_n per rule (Table 4.2).
    terms
        Each input's NB, ZE, PB sets; None: the partition of Fig. 4.1 as chosen here.
    """
    if kind not in ("it2", "t1"):
        raise ValueError(f"kind must be 'it2' or 't1', got {kind!r}")
    if terms is None:
        partition = it2_terms(fou) if kind == "it2" else t1_terms()
        terms = [partition, partition]
    coefficients = np.column_stack([np.zeros(9), np.asarray(a1, dtype=float), np.asarray(a2, dtype=float)])
    return RuleBase(
        terms,
        ANTECEDENTS,
        LinearConsequents(coefficients),
        tnorm=tnorm,
        term_names=[TERM_NAMES, TERM_NAMES],
    )
