"""A law's public workspace: its parameters, state and parts packed into one flat float64 array,
with a view of each, and the rows of the batch its kernel computes.

Every law mrrsim ships runs as a compiled kernel (:mod:`mrrsim.control.kernels`) called
``kernel(t, q, mode, tracking, tracking_layout, values, layout)``: ``values`` is the law's
:class:`Workspace` data and ``layout`` its integer header (sizes and flags), the offsets of its
segments and, last, the batch rows it computes. What the law holds (Kp, Θ, Ŵ, …) is a view of
``values``, so that it is always the current state.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from mrrsim.control.laws import ControlLaw, FloatArray, Parts


class Workspace:
    """Named float64 segments packed into one flat array, with a view of each.

    Parameters
    ----------
    segments
        The segments' names, in order.
    values
        Each segment's initial array (missing: empty).
    head
        Floats placed before the segments.
    """

    def __init__(self, segments: Sequence[str], values: dict[str, np.ndarray], head: Sequence[float] = ()) -> None:
        arrays = [np.ascontiguousarray(values.get(name, np.empty(0)), dtype=float) for name in segments]
        sizes = [a.size for a in arrays]
        self.offsets = np.cumsum([len(head), *sizes[:-1]]).astype(np.int64)
        self.data = np.concatenate([np.asarray(head, dtype=float), *[a.ravel() for a in arrays]])
        self._shapes = {name: (int(o), a.shape) for name, o, a in zip(segments, self.offsets, arrays)}

    def view(self, name: str) -> np.ndarray:
        """Segment ``name`` in its own shape, a view of :attr:`data`.

        Parameters
        ----------
        name
            A segment's name.
        """
        offset, shape = self._shapes[name]
        return self.data[offset : offset + int(np.prod(shape))].reshape(shape)


class Member:
    """One law's rows of a batch: its kernel with its ``values`` and ``layout`` and the parts it
    reports (views of ``values``), or, for a law with no kernel (a user's NumPy law), the law itself,
    called with the errors of its rows; ``needs``, the model terms its rows need each tick
    (:mod:`mrrsim.control.model_terms`)."""

    def __init__(
        self,
        rows: np.ndarray,
        kernel: Callable | None = None,
        values: FloatArray | None = None,
        layout: np.ndarray | None = None,
        parts: Parts | None = None,
        law: ControlLaw | None = None,
        needs: frozenset[str] = frozenset(),
    ) -> None:
        self.kernel, self.values, self.layout, self.law, self.needs = kernel, values, layout, law, frozenset(needs)
        self.parts: Parts = {} if parts is None else parts
        self.rows = np.asarray(rows, dtype=np.int64)
        self.slice = as_slice(self.rows)

    def bind(self, rows: np.ndarray) -> None:
        """Compute batch rows ``rows`` (as many as it has) from now on: a stack places its members."""
        rows = np.asarray(rows, dtype=np.int64)
        if rows.size != self.rows.size:
            raise ValueError(f"a law of {self.rows.size} rows cannot be bound to {rows.size}")
        self.rows, self.slice = rows, as_slice(rows)
        if self.layout is not None:
            self.layout[self.layout.size - rows.size :] = rows


def broadcast_rows(value, n: int, trailing: tuple[int, ...] = ()) -> np.ndarray:
    """A law parameter broadcast to n rows (a parameter of one row serves every row)."""
    value = np.asarray(value, dtype=float)
    if value.ndim > len(trailing) and value.shape[0] not in (1, n):
        raise ValueError(f"a parameter of {value.shape[0]} rows cannot run {n}")
    return np.broadcast_to(
        value.reshape(value.shape if value.ndim > len(trailing) else (1, *value.shape)), (n, *trailing)
    )


def as_slice(index: np.ndarray) -> np.ndarray | slice:
    """Consecutive indices as a slice (a view, cheaper than fancy indexing)."""
    if index.size and np.array_equal(index, np.arange(index[0], index[0] + index.size)):
        return slice(int(index[0]), int(index[0]) + index.size)
    return index
