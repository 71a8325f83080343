"""Laws of different kinds over the rows of one batch, called as one law.

The runs of one tracking group (one reference, control period and rate estimate) share one
:class:`~mrrsim.control.TrackingController`; when their controllers are of several kinds
(PD rows and fuzzy-PD rows, say), a :class:`Stack` places each law's kernels on its own rows,
so that the loop still makes one controller call per tick for the whole group.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from mrrsim.control.laws import ControlLaw
from mrrsim.control.runner import KernelLaw, members_of
from mrrsim.control.workspace import Member


class Stack(KernelLaw):
    """``members[k] = (law, rows)``: law k computes rows ``rows`` of the batch. Its kernels are its
    laws', each bound to its rows (a user's law without a kernel is called on its rows' errors);
    :meth:`row_parts` says which parts each row has.

    Parameters
    ----------
    members
        ``(law, rows)`` pairs: law k computes rows ``rows``; every row of the batch once.
    """

    def __init__(self, members: Sequence[tuple[ControlLaw, Sequence[int]]]) -> None:
        if not members:
            raise ValueError("a Stack needs at least one law")
        rows = np.concatenate([np.asarray(r, dtype=np.intp) for _, r in members])
        if not np.array_equal(np.sort(rows), np.arange(rows.size)):
            raise ValueError(f"the members' rows must be 0 … {rows.size - 1}, each once, got {sorted(rows.tolist())}")
        self.laws = [law for law, _ in members]
        self.index = [np.asarray(r, dtype=np.intp) for _, r in members]
        self._owner = np.empty(rows.size, dtype=np.intp)
        for k, index in enumerate(self.index):
            self._owner[index] = k
        self.reads_state = any(getattr(law, "reads_state", False) for law in self.laws)

    @property
    def rows(self) -> int:
        """The batch rows the members compute together."""
        return self._owner.size

    def reset(self, batch: int, n_joints: int) -> None:
        if batch != self.rows:
            raise ValueError(f"a Stack of {self.rows} rows cannot run a batch of {batch}")
        placed: list[Member] = []
        for law, index in zip(self.laws, self.index):
            law.reset(index.size, n_joints)
            for member in members_of(law, index.size):
                member.bind(index[member.rows])
                placed.append(member)
        self._packed(placed)

    def row_parts(self, row: int) -> frozenset[str] | None:
        k = self._owner[row]
        law = self.laws[k]
        own = getattr(law, "row_parts", lambda row: None)(int(np.flatnonzero(self.index[k] == row)[0]))
        if own is not None:
            return own
        member = next(m for m in self.kernels() if row in m.rows)
        return frozenset(member.parts)
