"""The compiled path of a :class:`~mrrsim.control.TrackingController`: one numba call per law per tick.

On the NumPy path a two-joint tick is some fifty small-array operations, each costing more in
NumPy's dispatch than in arithmetic. Here the controller's own work (reference, rate estimate,
errors) and each law's rows run as one fused loop (:mod:`mrrsim.control.kernels`), on workspaces
packed once at :meth:`~mrrsim.control.TrackingController.reset`.

Which path runs:

- :data:`ENV` (``MRRSIM_KERNELS=numpy`` or ``numba``), when set, decides for every controller
  (for debugging: the NumPy laws are the reference the compiled ones are tested against);
- otherwise the controller's ``kernels`` argument (an experiment's ``sim.kernels``, default
  ``numba``).

A law compiles if its class has a compiler in :data:`COMPILERS` (PD, the fuzzy-PD family with
its compensator, and stacks of those) and the compiler accepts it (trapezoidal sets, an engine
with a kernel in :data:`mrrsim.fuzzy.kernels.KERNELS`, a MultiSine or any other reference); a
law that does not, a user's say, runs on the NumPy path unchanged.

On the compiled path the law's state lives in the workspace, and the law's own attributes are
views of it (``FuzzyPD.theta``, ``RBFCompensator.weights``); the parts a step reports, and
:attr:`~mrrsim.control.TrackingController.last`, are views of buffers the next step
overwrites: copy what you keep.

Numba compiles each kernel on its first call and caches the machine code beside its source
(``__pycache__``). The cache notices edits to a kernel's own file, not to the kernels it calls
in another module: after editing :mod:`mrrsim.fuzzy.kernels`, delete the caches
(``find mrrsim -name '*.nb[ic]' -delete``).
"""

from __future__ import annotations

import os
from typing import Callable, Sequence

import numpy as np

from mrrsim.control.laws import ControlLaw, FloatArray, JointState, Parts
from mrrsim.control.rate import RateEstimator
from mrrsim.control.reference import MultiSine, Reference
from mrrsim.fuzzy.coverage import require_coverage

ENV = "MRRSIM_KERNELS"
PATHS = ("numba", "numpy")


def chosen_path(setting: str = "numba") -> str:
    """The path a controller takes: :data:`ENV` if set, else ``setting``; each one of :data:`PATHS`."""
    value = os.environ.get(ENV) or setting
    if value not in PATHS:
        source = f"the environment variable {ENV}" if os.environ.get(ENV) else "kernels"
        raise ValueError(f"{source} must be one of {PATHS}, got {value!r}")
    return value


class Workspace:
    """Named float64 segments packed into one flat array, with a view of each."""

    def __init__(self, segments: Sequence[str], values: dict[str, np.ndarray], head: Sequence[float] = ()) -> None:
        arrays = [np.ascontiguousarray(values.get(name, np.empty(0)), dtype=float) for name in segments]
        sizes = [a.size for a in arrays]
        self.offsets = np.cumsum([len(head), *sizes[:-1]]).astype(np.int64)
        self.data = np.concatenate([np.asarray(head, dtype=float), *[a.ravel() for a in arrays]])
        self._shapes = {name: (int(o), a.shape) for name, o, a in zip(segments, self.offsets, arrays)}

    def view(self, name: str) -> np.ndarray:
        """Segment ``name`` in its own shape, a view of :attr:`data`."""
        offset, shape = self._shapes[name]
        return self.data[offset : offset + int(np.prod(shape))].reshape(shape)


class Member:
    """One law's rows on the compiled path: its kernel, workspace (``ws``, ``wi``) and parts (views)."""

    def __init__(self, kernel: Callable, ws: np.ndarray, wi: np.ndarray, parts: Parts) -> None:
        self.kernel, self.ws, self.wi, self.parts = kernel, ws, wi, parts


Compiler = Callable[[ControlLaw, np.ndarray, int], "list[tuple[Member, slice | np.ndarray]] | None"]
COMPILERS: dict[type, Compiler] = {}
"""Law class → compiler(law, batch rows (int array), n_joints): the law's members with their rows,
or None where the law cannot compile. Laws are reset before they compile."""


def register_compiler(cls: type, compiler: Compiler) -> None:
    """Give law class ``cls`` (exactly; subclasses compile only if registered themselves) a compiler."""
    COMPILERS[cls] = compiler


def members(law: ControlLaw, rows: np.ndarray, n_joints: int):
    """The compiled members of ``law`` for batch rows ``rows``, or None if it does not compile."""
    compiler = COMPILERS.get(type(law))
    return None if compiler is None else compiler(law, rows, n_joints)


def compile_tracking(
    law: ControlLaw, reference: Reference, rate: RateEstimator, q: FloatArray
) -> CompiledTracking | None:
    """The compiled tick of a controller just reset on angles q (B, J), or None if its law does not compile."""
    import mrrsim.control.compilers  # noqa: F401  (registers mrrsim's laws)

    found = members(law, np.arange(q.shape[0]), q.shape[1])
    return None if found is None else CompiledTracking(found, reference, rate, q)


class CompiledTracking:
    """A TrackingController's tick on the compiled path, for a batch of (B, J) angles after reset."""

    def __init__(
        self,
        law_members: list[tuple[Member, slice | np.ndarray]],
        reference: Reference,
        rate: RateEstimator,
        q: FloatArray,
    ) -> None:
        from mrrsim.control import kernels as ck

        self._ck = ck
        batch, n_joints = q.shape
        self.reference = reference
        sine = isinstance(reference, MultiSine)
        rows = (batch, n_joints)
        values = {name: np.zeros(rows) for name in ("e", "e_dot", "qd_est", "tau", "q", "qd_d_rows")}
        values["q_d"], values["qd_d"] = np.zeros(n_joints), np.zeros(n_joints)
        if sine:
            r = reference
            values["ref"] = np.concatenate([r.amplitude, r._omega, r.phase, r._rate_amplitude, r.offset[None]])
        values["prev"], values["rate"] = rate._previous, rate._rate
        space = Workspace(ck.TRACK, values, head=(rate.alpha, rate.period))
        self.tf = space.data
        components = reference.amplitude.shape[0] if sine else 0
        head = {ck.T_B: batch, ck.T_J: n_joints, ck.T_K: components, ck.T_FRESH: int(rate._fresh)}
        self.ti = np.array([head[k] for k in range(ck.T_HEAD)] + list(space.offsets), dtype=np.int64)
        self._given = None if sine else (space.view("q_d"), space.view("qd_d"))
        self.members = [m for m, _ in law_members]
        self.workspaces = [self.tf, *(m.ws for m in self.members)]
        """Every flat array the reported series are views of (the record gathers from them)."""
        self.tau = space.view("tau")
        self.own: Parts = {
            "q_d": space.view("q_d")[None],
            "qd_d": space.view("qd_d")[None],
            **{k: space.view(k) for k in ("e", "e_dot", "qd_est", "tau")},
        }
        self._state = tuple(space.view(k) for k in ("q", "qd_est", "qd_d_rows"))
        if len(law_members) == 1 and isinstance(law_members[0][1], slice) and law_members[0][1] == slice(0, batch):
            self.parts = self.members[0].parts
        else:
            from mrrsim.control.stack import StackedParts

            self.parts = StackedParts(batch, [(r, m.parts) for m, r in law_members])

    def step(self, t: float, q: FloatArray) -> FloatArray:
        """τ (a view of :attr:`tau`) for measured angles q (B, J) at time t."""
        if self._given is not None:
            self._given[0][:], self._given[1][:] = self.reference(t)
        if not q.flags.c_contiguous:
            q = np.ascontiguousarray(q)
        tracked, tf, ti = self._ck.TRACKED, self.tf, self.ti
        for m in self.members:
            status = m.kernel(t, q, tracked, tf, ti, m.ws, m.wi)
            if status:
                self._uncovered(status)
        ti[self._ck.T_FRESH] = 0  # the rate estimate has had its first sample
        return self.tau

    def call(self, e: FloatArray, e_dot: FloatArray, state: JointState | None = None) -> tuple[FloatArray, Parts]:
        """The law alone on given errors (and state): τ and the parts, as ``law(e, e_dot, dt, state=...)``."""
        own = self.own
        own["e"][:], own["e_dot"][:] = e, e_dot
        if state is not None:
            for buffer, value in zip(self._state, state):
                buffer[:] = value
        for m in self.members:
            status = m.kernel(0.0, self._state[0], self._ck.GIVEN, self.tf, self.ti, m.ws, m.wi)
            if status:
                self._uncovered(status)
        return self.tau, self.parts

    def _uncovered(self, status: int) -> None:
        """Raise the NumPy path's CoverageError for the flat (row, joint) index status − 1."""
        total = np.ones(self.tau.shape)
        total.flat[status - 1] = 0.0
        require_coverage(total, "lower")
