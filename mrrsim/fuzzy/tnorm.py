"""t-norms that combine antecedent memberships into a rule's firing strength, (2.4), (2.18)–(2.19).

A t-norm is a binary NumPy ufunc: a rule's strength is the memberships of its inputs combined
pairwise in input order, ``T(T(μ₁, μ₂), μ₃)``, and ``T.reduce`` combines along an axis.
"""

from __future__ import annotations

import numpy as np

from mrrsim.registry import Registry

TNorm = np.ufunc


def _has_kernel(name: str, tnorm: TNorm) -> None:
    """Refuse a t-norm the compiled firing (:mod:`mrrsim.control.kernels`) has no branch for: it
    computes the product and the minimum only, so another t-norm would silently fire as the product."""
    if tnorm is not np.multiply and tnorm is not np.minimum:
        raise ValueError(
            f"t-norm {name!r} has no branch in the compiled firing, which computes np.multiply and np.minimum only"
        )


#: The algebraic product (the one the thesis's examples use) and the minimum; the compiled firing
#: (mrrsim.control.kernels) takes both, and no other.
TNORMS: Registry[TNorm] = Registry("t-norm", check=_has_kernel)
TNORMS.register("product", np.multiply)
TNORMS.register("minimum", np.minimum)


def resolve_tnorm(name: str) -> TNorm:
    """The t-norm called ``name``, with an error that lists the known ones."""
    return TNORMS.resolve(name)
