"""Laws of different kinds over the rows of one batch, called as one law.

The runs of one tracking group (one reference, control period and rate estimate) share one
:class:`~mrrsim.control.TrackingController`; when their controllers are of several kinds
(PD rows and fuzzy-PD rows, say), a :class:`Stack` hands each law its own rows, so that the
loop still makes one controller call per tick for the whole group.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Sequence

import numpy as np

from mrrsim.control.laws import ControlLaw, FloatArray, JointState, Parts


class Stack(ControlLaw):
    """``members[k] = (law, rows)``: law k computes rows ``rows`` of the batch.

    Its parts are :class:`StackedParts`: each member's own by rows, merged over the batch only
    when read (the loop records the blocks as they are, one copy each); :meth:`row_parts` says
    which parts each row has.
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
        self._reads = [getattr(law, "reads_state", False) for law, _ in members]
        self.reads_state = any(self._reads)

    @property
    def rows(self) -> int:
        return self._owner.size

    def reset(self, batch: int, n_joints: int) -> None:
        if batch != self.rows:
            raise ValueError(f"a Stack of {self.rows} rows cannot run a batch of {batch}")
        for (law, _), index in zip(self.members, self._index):
            law.reset(index.size, n_joints)

    def __call__(
        self, e: FloatArray, e_dot: FloatArray, dt: float, state: JointState | None = None
    ) -> tuple[FloatArray, StackedParts]:
        tau = np.empty_like(e)
        blocks = []
        for k, (law, rows) in enumerate(self.members):
            if self._reads[k]:
                tau[rows], parts = law(e[rows], e_dot[rows], dt, state=state.rows(rows))
            else:
                tau[rows], parts = law(e[rows], e_dot[rows], dt)
            if not self._keys[k]:
                self.note_parts(k, parts)
            blocks.append((rows, parts))
        return tau, StackedParts(self.rows, blocks)

    def note_parts(self, k: int, keys) -> None:
        """Member k reports the parts ``keys``: noted at its first call, or by whoever runs it instead
        (the compiled path, :mod:`mrrsim.control.compilers`)."""
        self._keys[k] = frozenset(keys)

    def row_parts(self, row: int) -> frozenset[str] | None:
        k = self._owner[row]
        law = self.members[k][0]
        own = getattr(law, "row_parts", lambda row: None)(int(np.flatnonzero(self._index[k] == row)[0]))
        return self._keys[k] if own is None else own


class StackedParts(Mapping):
    """A stack's parts as ``blocks`` of (rows, that law's parts); read by key, a part is merged
    over the whole batch, NaN in the rows whose law does not report it."""

    def __init__(self, rows: int, blocks: list[tuple[slice | np.ndarray, Parts]]) -> None:
        self.rows, self.blocks = rows, blocks

    def __getitem__(self, key: str) -> FloatArray:
        merged = None
        for rows, parts in self.blocks:
            if key in parts:
                value = parts[key]
                if merged is None:
                    merged = np.full((self.rows,) + np.shape(value)[1:], np.nan)
                merged[rows] = value
        if merged is None:
            raise KeyError(key)
        return merged

    def __iter__(self) -> Iterator[str]:
        return iter(dict.fromkeys(key for _, parts in self.blocks for key in parts))

    def __len__(self) -> int:
        return sum(1 for _ in self)


def as_slice(index: np.ndarray) -> np.ndarray | slice:
    """Consecutive indices as a slice (a view, cheaper than fancy indexing)."""
    if index.size and np.array_equal(index, np.arange(index[0], index[0] + index.size)):
        return slice(int(index[0]), int(index[0]) + index.size)
    return index
