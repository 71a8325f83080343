"""The m/n engine's four weights of Chapter 3's loops, as one object."""

from __future__ import annotations

import dataclasses
from typing import Any


@dataclasses.dataclass(frozen=True)
class Weights:
    """m, n of the plant's TSK model (3.62) and m′, n′ of the controller's (3.55), (3.104): each
    output is m·(lower-firing term) + n·(upper-firing term), (3.29). A T1 plant (Sec. 3.4) has
    m = 1, n = 0, and the default m′ = 1, n′ = 0 is a T1 controller. ``m_prime`` and ``n_prime``
    may be cvxpy Parameters where an LMI search re-solves over them."""

    m: Any = 1.0
    n: Any = 0.0
    m_prime: Any = 1.0
    n_prime: Any = 0.0

    def controller(self, m_prime: Any, n_prime: Any) -> Weights:
        """The same plant weights with the controller's m′, n′."""
        return dataclasses.replace(self, m_prime=m_prime, n_prime=n_prime)
