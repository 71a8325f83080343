"""t-norms that combine antecedent memberships into a rule's firing strength, (2.4), (2.18)–(2.19).

A t-norm is a binary NumPy ufunc: a rule's strength is the memberships of its inputs combined
pairwise in input order, ``T(T(μ₁, μ₂), μ₃)``, and ``T.reduce`` combines along an axis.
"""

from __future__ import annotations

import numpy as np

from mrrsim.registry import Registry

TNorm = np.ufunc

#: The algebraic product (the one the thesis's examples use) and the minimum; the compiled firing
#: (mrrsim.control.kernels) takes both.
TNORMS: Registry[TNorm] = Registry("t-norm")
TNORMS.register("product", np.multiply)
TNORMS.register("minimum", np.minimum)


def resolve_tnorm(name: str) -> TNorm:
    """The t-norm called ``name``, with an error that lists the known ones."""
    return TNORMS.resolve(name)
