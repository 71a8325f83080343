"""Laws of different kinds over the rows of one batch, called as one law.

The runs of one tracking group (one reference, control period and rate estimate) share one
:class:`~mrrsim.control.TrackingController`; when their controllers are of several kinds
(PD rows and fuzzy-PD rows, say), a :class:`Stack` hands each law its own rows, so that the
loop still makes one controller call per tick for the whole group.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from mrrsim.control.laws import ControlLaw, FloatArray, Parts


class Stack(ControlLaw):
    """``members[k] = (law, rows)``: law k computes rows ``rows`` of the batch.

    The parts of all members are merged into arrays over the whole batch; rows whose law does
    not report a part hold NaN there, and :meth:`row_parts` says which parts each row has.
    The merged arrays are reused from tick to tick: a caller that keeps them copies them (the
    loop does).
    """

    def __init__(self, members: Sequence[tuple[ControlLaw, Sequence[int]]]) -> None:
        if not members:
            raise ValueError("a Stack needs at least one law")
        rows = np.concatenate([np.asarray(r, dtype=np.intp) for _, r in members])
        if not np.array_equal(np.sort(rows), np.arange(rows.size)):
            raise ValueError(f"the members' rows must be 0 … {rows.size - 1}, each once, got {sorted(rows.tolist())}")
        self._index = [np.asarray(r, dtype=np.intp) for _, r in members]
        self.members = [(law, as_slice(index)) for (law, _), index in zip(members, self._index)]
        self._owner = np.empty(rows.size, dtype=np.intp)
        for k, index in enumerate(self._index):
            self._owner[index] = k
        self._keys: list[frozenset[str]] = [frozenset()] * len(members)
        self._parts: Parts = {}

    @property
    def rows(self) -> int:
        return self._owner.size

    def reset(self, batch: int, n_joints: int) -> None:
        if batch != self.rows:
            raise ValueError(f"a Stack of {self.rows} rows cannot run a batch of {batch}")
        for (law, _), index in zip(self.members, self._index):
            law.reset(index.size, n_joints)
        self._parts = {}

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        tau = np.empty_like(e)
        merged = self._parts
        for k, (law, rows) in enumerate(self.members):
            tau[rows], parts = law(e[rows], e_dot[rows], dt)
            if not self._keys[k]:
                self._keys[k] = frozenset(parts)
            for key, value in parts.items():
                buffer = merged.get(key)
                if buffer is None:
                    buffer = merged[key] = np.full((self.rows,) + np.shape(value)[1:], np.nan)
                buffer[rows] = value
        return tau, merged

    def row_parts(self, row: int) -> frozenset[str] | None:
        k = self._owner[row]
        law = self.members[k][0]
        own = getattr(law, "row_parts", lambda row: None)(int(np.flatnonzero(self._index[k] == row)[0]))
        return self._keys[k] if own is None else own


def as_slice(index: np.ndarray) -> np.ndarray | slice:
    """Consecutive indices as a slice (a view, cheaper than fancy indexing)."""
    if index.size and np.array_equal(index, np.arange(index[0], index[0] + index.size)):
        return slice(int(index[0]), int(index[0]) + index.size)
    return index
