"""The loop's record: every run's per-tick arrays and controller internals, where each run
stopped and why, the Traces cut from them, and the blocks streamed while the loop runs."""

from __future__ import annotations

from typing import Callable

import numpy as np

from mrrsim.sim.trace import Trace

#: Controller outputs that the Trace records in its own fields.
_IN_TRACE = frozenset({"q_d", "qd_d", "tau"})
_FIELDS = ("q", "qd", "q_meas", "q_d", "qd_d", "tau_cmd", "tau")


class TraceBuffers:
    """Preallocated (ticks, runs, J) arrays, the groups' internals, and each run's end."""

    def __init__(self, n_ticks: int, n_runs: int, n_joints: int, period: float, groups, keep_internals: bool):
        self.record = {k: np.full((n_ticks, n_runs, n_joints), np.nan) for k in _FIELDS}
        self.record["tau_d"] = np.zeros((n_ticks, n_runs, n_joints))
        self.groups, self.keep_internals = groups, keep_internals
        self.internals: list[dict[str, np.ndarray]] = [{} for _ in range(len(groups))]  # key -> (ticks, rows, ...)
        self._plans: list[list | None] = [None] * len(groups)  # per group: (block, key, buffer) to copy each tick
        self.length = np.full(n_runs, n_ticks)
        self.failure: list[str | None] = [None] * n_runs
        self.active = np.ones(n_runs, dtype=bool)
        self.t = np.arange(n_ticks) * period

    def stop(self, which: np.ndarray, k: int, reason: Callable[[int], str]) -> np.ndarray:
        """Stop the runs in ``which`` at tick k; the ids of those still active."""
        for i in np.flatnonzero(which):
            self.failure[i], self.length[i], self.active[i] = f"t = {self.t[k]:.3f} s: {reason(i)}", k, False
        return np.flatnonzero(self.active)

    def group_tick(self, g: int, k: int, rows, q_meas: np.ndarray, controller) -> None:
        """Tick k of group g: what its encoders measured and what its controller reported, each
        block of the controller's series copied once into the group's buffers."""
        r, own = self.record, controller.own
        r["q_meas"][k, rows], r["q_d"][k, rows], r["qd_d"][k, rows] = q_meas, own["q_d"], own["qd_d"]
        if not self.keep_internals:
            return
        blocks = controller.blocks
        plan = self._plans[g]
        if plan is None:  # the first tick: a buffer per series, and which block fills which rows
            self.internals[g] = self._allocate(blocks, self.groups.sizes[g])
            plan = self._plans[g] = [
                (b, key, self.internals[g][key])
                for b, (_, series) in enumerate(blocks)
                for key in series
                if key not in _IN_TRACE
            ]
        for b, key, buffer in plan:
            block_rows, series = blocks[b]
            buffer[k, block_rows] = series[key]

    def _allocate(self, blocks, rows: int) -> dict[str, np.ndarray]:
        """A NaN-filled (ticks, rows, …) buffer for every series of the blocks but those the Trace holds."""
        shapes = {key: np.shape(v)[1:] for _, series in blocks for key, v in series.items() if key not in _IN_TRACE}
        return {key: np.full((len(self.t), rows) + shape, np.nan) for key, shape in shapes.items()}

    def plant_tick(self, k: int, q, qd, commands, tau, tau_d) -> None:
        """Tick k's true state, commanded and applied torques and disturbance."""
        r = self.record
        r["q"][k], r["qd"][k], r["tau_cmd"][k], r["tau"][k] = q, qd, commands, tau
        if tau_d is not None:
            r["tau_d"][k] = tau_d

    def traces(self, start: int, stop: int) -> list[Trace]:
        """Every run's ticks [start, stop), cut at the tick where the run stopped."""
        out = []
        for i in range(len(self.length)):
            span = slice(start, max(start, min(stop, int(self.length[i]))))
            fields = {name: values[span, i] for name, values in self.record.items()}
            row, meaningful = self.groups.row_of[i], self.groups.row_parts(i)
            controller = {
                key: v[span, row]
                for key, v in self.internals[self.groups.group_of[i]].items()
                if meaningful is None or key in meaningful
            }
            ended = self.failure[i] if self.length[i] <= stop else None
            out.append(Trace(t=self.t[span], controller=controller, failure=ended, **fields))
        return out


class BlockStream:
    """Hands ``on_block`` the ticks recorded since the last block, every ``block_ticks`` ticks."""

    def __init__(self, buffers: TraceBuffers, on_block: Callable[[list[Trace]], None] | None, block_ticks: int):
        if block_ticks < 1:
            raise ValueError(f"block_ticks must be >= 1, got {block_ticks}")
        self.buffers, self.on_block, self.block_ticks = buffers, on_block, block_ticks
        self.done = self.flushed = 0  # ticks completely recorded; ticks handed on

    def recorded(self, k: int) -> None:
        """Tick k is completely recorded."""
        self.done = k + 1

    def hand_on_if_full(self) -> None:
        if self.done - self.flushed >= self.block_ticks:
            self.flush()

    def flush(self) -> None:
        """Hand on every tick recorded since the last block."""
        if self.on_block is not None and self.done > self.flushed:
            start, self.flushed = self.flushed, self.done
            self.on_block(self.buffers.traces(start, self.done))
