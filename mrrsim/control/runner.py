"""What runs a law's tick: the controller's own floats (reference, rate estimate, errors, τ) and the
law's members, each a kernel of :mod:`mrrsim.control.kernels` or a user's NumPy law.

A :class:`~mrrsim.control.TrackingController` holds one :class:`Runner` per reset and calls
:meth:`Runner.step` each tick: one kernel call per member, the reference, rate estimate and
errors of the member's rows fused into it. A law called on its own (``law(e, e_dot, dt)``, a
:class:`KernelLaw`) runs the same kernels through :meth:`Runner.call` on given errors.

Numba compiles each kernel on its first call and caches the machine code beside its source
(``__pycache__``). The cache notices edits to a kernel's own file, not to the kernels it calls
in another module: after editing :mod:`mrrsim.fuzzy.kernels`, delete the caches
(``find mrrsim -name '*.nb[ic]' -delete``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

import numpy as np

from mrrsim.control import kernels as ck
from mrrsim.control.laws import ControlLaw, FloatArray, JointState, Parts
from mrrsim.control.model_terms import TERMS
from mrrsim.control.rate import STATES, RateFilter
from mrrsim.control.reference import MultiSine, Reference
from mrrsim.control.workspace import Member, Workspace
from mrrsim.fuzzy.coverage import require_coverage


def members_of(law: ControlLaw, batch: int) -> list[Member]:
    """The members that compute ``law`` (reset for ``batch`` rows): its kernels, or the law itself."""
    kernels = getattr(law, "kernels", None)
    if kernels is not None:
        return kernels()
    return [Member(np.arange(batch), law=law, needs=getattr(law, "model_terms", frozenset()))]


class Runner:
    """A law's members over a batch of (B, J), with the controller's floats (:data:`~mrrsim.control.kernels.TRACK`).

    ``reference`` and ``rate`` (with ``initial_rate``, the rate (B, J) assumed at the first tick)
    make :meth:`step` track; without them only :meth:`call` runs. The series it reports, :attr:`own`, :attr:`tau` and the kernels' parts, are views of
    buffers that the next tick overwrites: copy what you keep.
    """

    def __init__(
        self,
        members: list[Member],
        batch: int,
        n_joints: int,
        reference: Reference | None = None,
        rate: RateFilter | None = None,
        initial_rate: FloatArray | None = None,
    ) -> None:
        for m in members:
            if m.rows.size and (m.rows.min() < 0 or m.rows.max() >= batch):
                raise ValueError(f"a law's rows {m.rows.tolist()} lie outside a batch of {batch}; call the whole stack")
        self.batch, self.n_joints, self.members, self.reference = batch, n_joints, members, reference
        sine = isinstance(reference, MultiSine)
        rows = (batch, n_joints)
        per_row = ("e", "e_dot", "qd_est", "tau", "q", "qd_d_rows", "qdd_d_rows", "gravity", "bias")
        values = {name: np.zeros(rows) for name in per_row}
        values["q_d"], values["qd_d"], values["qdd_d"] = np.zeros(n_joints), np.zeros(n_joints), np.zeros(n_joints)
        values["mass"], values["friction"] = np.zeros((*rows, n_joints)), np.zeros((*rows, 2))
        if sine:
            r = reference
            values["ref"] = np.concatenate([r.amplitude, r.omega, r.phase, r.rate_amplitude, r.offset[None]])
        fresh = 0
        if rate is not None:  # fresh from its reset: the first tick starts the filter's state
            values["state"], values["rate"], fresh = np.zeros((*rows, STATES)), initial_rate, 1
        head = np.zeros(ck.TRACK_FLOATS) if rate is None else np.concatenate([[rate.period], rate.coefficients()])
        space = Workspace(ck.TRACK, values, head=head)
        self.tracking = space.data
        components = reference.amplitude.shape[0] if sine else 0
        head = {ck.TRACK_ROWS: batch, ck.TRACK_JOINTS: n_joints, ck.TRACK_COMPONENTS: components, ck.TRACK_FRESH: fresh}
        self.tracking_layout = np.array([head[k] for k in range(ck.TRACK_HEAD)] + list(space.offsets), dtype=np.int64)
        self._given = None if sine else (space.view("q_d"), space.view("qd_d"), space.view("qdd_d"))
        self.workspaces = [self.tracking, *(m.values for m in members if m.kernel is not None)]
        """Every flat array the reported series are views of (the record gathers from them)."""
        self.tau = space.view("tau")
        self.own: Parts = {
            "q_d": space.view("q_d")[None],
            "qd_d": space.view("qd_d")[None],
            **{k: space.view(k) for k in ("e", "e_dot", "qd_est", "tau")},
        }
        self._state = tuple(space.view(k) for k in ("q", "qd_est", "qd_d_rows", "qdd_d_rows", *TERMS))
        self.needs: frozenset[str] = frozenset().union(*(m.needs for m in members))
        """The model terms the members need each tick (:mod:`mrrsim.control.model_terms`)."""
        self.model_rows = np.flatnonzero(np.isin(np.arange(batch), [r for m in members if m.needs for r in m.rows]))
        """The batch rows whose laws need them."""
        self.terms: Parts = {name: space.view(name) for name in TERMS}
        """The model terms' buffers over the batch (the loop writes the :attr:`model_rows`)."""
        self.model: Callable[[FloatArray, FloatArray], None] | None = None
        self._all = np.arange(batch, dtype=np.int64)
        self._rate_input = space.view("state")[..., 0] if rate is not None else None
        whole = len(members) == 1 and members[0].slice == slice(0, batch)
        self.parts: Parts = _Single(members[0]) if whole else StackedParts(batch, members)

    def step(self, t: float, q: FloatArray, mode: int = ck.TRACKED, rate: FloatArray | None = None) -> FloatArray:
        """τ (a view of :attr:`tau`) for measured angles q (B, J) at time t (``mode`` GIVEN: the
        errors and state already in place, as :meth:`call` puts them); ``rate`` (B, J), an
        estimate made outside (the loop's observer), becomes the rate filter's first state, which
        the ``observer`` estimator passes through."""
        if rate is not None:
            self._rate_input[:] = rate
        if self._given is not None and mode == ck.TRACKED:
            self._given[0][:], self._given[1][:] = self.reference(t)
            if self.needs:
                self._given[2][:] = self.reference.acceleration(t)
        if not q.flags.c_contiguous:
            q = np.ascontiguousarray(q)
        tracking, layout = self.tracking, self.tracking_layout
        if self.needs and mode == ck.TRACKED:  # the estimate first, then the model terms there, then the laws
            if self.model is None:
                raise RuntimeError(
                    f"the law needs the robot's model terms ({', '.join(sorted(self.needs))}) and nothing supplies "
                    "them: the simulator does, or TrackingController.supply(model)"
                )
            ck.track(t, q, mode, tracking, layout, self._all)
            self.model(self._state[0], self._state[1])
            mode = ck.GIVEN
        for m in self.members:
            if m.kernel is None:
                self._python(m, t, q, mode)
                continue
            status = m.kernel(t, q, mode, tracking, layout, m.values, m.layout)
            if status:
                self._uncovered(status)
        layout[ck.TRACK_FRESH] = 0  # the rate estimate has had its first sample
        return self.tau

    def call(
        self, e: FloatArray, e_dot: FloatArray, dt: float, state: JointState | None = None
    ) -> tuple[FloatArray, Parts]:
        """The law alone on given errors (and state) over ``dt`` s: τ and the parts, views."""
        own = self.own
        own["e"][:], own["e_dot"][:] = e, e_dot
        if state is not None:
            for buffer, value in zip(self._state, state):
                if value is not None:
                    buffer[:] = value
        self.tracking[ck.PERIOD] = dt
        return self.step(0.0, self._state[0], ck.GIVEN), self.parts

    def _python(self, m: Member, t: float, q: FloatArray, mode: int) -> None:
        """A user's law on its rows: the controller's work for them first (in a kernel), then the law."""
        if mode == ck.TRACKED:
            ck.track(t, q, mode, self.tracking, self.tracking_layout, m.rows)
        rows, law = m.slice, m.law
        e, e_dot, dt = self.own["e"][rows], self.own["e_dot"][rows], self.tracking[ck.PERIOD]
        if getattr(law, "reads_state", False):
            tau, m.parts = law(e, e_dot, dt, state=JointState(*(s[rows] for s in self._state)))
        else:
            tau, m.parts = law(e, e_dot, dt)
        self.tau[rows] = tau

    def _uncovered(self, status: int) -> None:
        """Raise the fuzzy core's CoverageError for the flat (row, joint) index status − 1."""
        total = np.ones(self.tau.shape)
        total.flat[status - 1] = 0.0
        require_coverage(total, "lower")


class KernelLaw(ControlLaw):
    """A law whose tick is a kernel: :meth:`reset` packs its workspace into :meth:`kernels`, and a
    call on given errors runs them (τ and parts are views that the next call overwrites)."""

    _members: list[Member] | None = None
    _runner: Runner | None = None

    def kernels(self) -> list[Member]:
        """The members that compute the law's rows, packed at :meth:`reset`."""
        if self._members is None:
            raise RuntimeError("call reset() before the first tick")
        return self._members

    def _packed(self, members: list[Member]) -> None:
        """Hold the members a reset packed (and forget the runner of the last reset)."""
        self._members, self._runner = members, None

    def __call__(
        self, e: FloatArray, e_dot: FloatArray, dt: float, state: JointState | None = None
    ) -> tuple[FloatArray, Parts]:
        runner = self._runner
        if runner is None or (runner.batch, runner.n_joints) != np.shape(e):
            runner = self._runner = Runner(self.kernels(), *np.shape(e))
        if self.reads_state and state is None:
            raise ValueError(f"a {type(self).__name__} law that reads the joint state needs state=JointState(...)")
        return runner.call(e, e_dot, dt, state)


class _Single(Mapping):
    """The parts of a runner's one member, read live (a user's law returns new ones each tick)."""

    def __init__(self, member: Member) -> None:
        self.member = member

    def __getitem__(self, key: str) -> FloatArray:
        return self.member.parts[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.member.parts)

    def __len__(self) -> int:
        return len(self.member.parts)


def part_shapes(blocks: list[tuple[slice | np.ndarray, Parts]], skip: frozenset[str] = frozenset()) -> dict[str, tuple]:
    """Each part's shape past the batch axis over every block that reports it: the largest along
    each axis, since members may differ there (Θ of 2 × rules per joint: rule bases of several
    sizes); a smaller block fills the leading entries and NaN the rest."""
    shapes: dict[str, tuple] = {}
    for _, series in blocks:
        for key, value in series.items():
            if key not in skip:
                shape = np.shape(value)[1:]
                shapes[key] = tuple(max(a, b) for a, b in zip(shapes.get(key, shape), shape))
    return shapes


class StackedParts(Mapping):
    """The parts of several members, each over its rows (:attr:`blocks`); read by key, a part is
    merged over the whole batch, NaN in the rows whose law does not report it."""

    def __init__(self, rows: int, members: list[Member]) -> None:
        self.rows, self.members = rows, members

    @property
    def blocks(self) -> list[tuple[slice | np.ndarray, Parts]]:
        """(rows, that member's parts) per member."""
        return [(m.slice, m.parts) for m in self.members]

    def __getitem__(self, key: str) -> FloatArray:
        shape = part_shapes(self.blocks).get(key)
        if shape is None:
            raise KeyError(key)
        merged = np.full((self.rows, *shape), np.nan)
        for rows, parts in self.blocks:
            if key in parts:
                value = parts[key]
                merged[(rows, *(slice(0, n) for n in np.shape(value)[1:]))] = value
        return merged

    def __iter__(self) -> Iterator[str]:
        return iter(dict.fromkeys(key for _, parts in self.blocks for key in parts))

    def __len__(self) -> int:
        return sum(1 for _ in self)
