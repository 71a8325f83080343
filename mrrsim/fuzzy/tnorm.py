"""t-norms that combine antecedent memberships into a rule's firing strength, (2.4), (2.18)–(2.19)."""

from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import NDArray

TNorm = Callable[..., NDArray[np.float64]]


def product(mu: NDArray[np.float64], axis: int = -1) -> NDArray[np.float64]:
    """Algebraic product t-norm, the one the thesis's examples use."""
    return np.multiply.reduce(mu, axis=axis)


def minimum(mu: NDArray[np.float64], axis: int = -1) -> NDArray[np.float64]:
    """Minimum t-norm."""
    return np.minimum.reduce(mu, axis=axis)


TNORMS: dict[str, TNorm] = {"product": product, "minimum": minimum}


def resolve_tnorm(name: str) -> TNorm:
    """The t-norm called ``name``, with an error that lists the known ones."""
    try:
        return TNORMS[name]
    except KeyError:
        raise ValueError(f"unknown t-norm {name!r}; expected one of {sorted(TNORMS)}") from None
