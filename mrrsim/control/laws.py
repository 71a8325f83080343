"""The interface every control law implements, mrrsim's or a user's.

Every law is batch-first: ``law(e, e_dot, dt)`` takes tracking errors of shape (B, J) (rad,
rad/s; B runs, J joints) and returns the joint-side torque τ (B, J) in N·m with a dict of its
components and internals, each an array with leading (B, J) or (B,) axes. A law that needs more
than the errors (the compensator u_e of (4.22) needs q, q̇ and q̇_d) sets ``reads_state`` and is
called ``law(e, e_dot, dt, state=JointState(...))``. State (an adapted Θ) lives in attributes
and :meth:`ControlLaw.reset` restores it. A law built from config rows
(:mod:`mrrsim.control.registry`) has one row per controller: row b of its parameters is
controller b's.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Parts = dict[str, FloatArray]


class JointState(NamedTuple):
    """What a law that ``reads_state`` gets beside the errors, each with leading (B, J): the measured
    angles q (rad), their estimated rates q̇ (rad/s), the reference's rates q̇_d (rad/s) and
    accelerations q̈_d (rad/s²), and the robot's model terms at (q, q̇) that a law asks for
    (:mod:`mrrsim.control.model_terms`): g(q) and c(q, q̇) + g(q) (N·m), M(q) (B, J, J; kg·m²) and the
    friction model's Coulomb (N·m) and viscous (N·m·s/rad) coefficients (B, J, 2); None where not given."""

    q: FloatArray
    qd: FloatArray
    qd_d: FloatArray
    qdd_d: FloatArray | None = None
    gravity: FloatArray | None = None
    bias: FloatArray | None = None
    mass: FloatArray | None = None
    friction: FloatArray | None = None

    def rows(self, rows: slice | np.ndarray) -> JointState:
        """The state of batch rows ``rows``.

        Parameters
        ----------
        rows
            The rows, a slice or an index array.
        """
        return JointState(*(None if value is None else value[rows] for value in self))


class ControlLaw:
    """τ = law(e, ė): the interface every controller implements, mrrsim's or a user's."""

    reads_state: bool = False
    """Whether the law is called with ``state=JointState(...)`` besides the errors."""
    model_terms: frozenset[str] = frozenset()
    """The robot's model terms the law needs at each tick (:data:`mrrsim.control.model_terms.TERMS`),
    which the loop computes; a law that needs any also ``reads_state``."""

    def reset(self, batch: int, n_joints: int) -> None:
        """Prepare for ``batch`` runs of ``n_joints`` joints, restoring any initial state.

        Parameters
        ----------
        batch
            The batch's rows (runs) the law will compute.
        n_joints
            J, the joints per row.
        """

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        raise NotImplementedError

    def row_parts(self, row: int) -> frozenset[str] | None:
        """The parts that mean something for ``row``; None: every part the law returns.

        Parameters
        ----------
        row
            A batch row.
        """
        return None
