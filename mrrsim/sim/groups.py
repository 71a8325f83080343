"""Controller groups: runs that share one TrackingController, called once per tick with their
measured angles stacked in run order (a batch-first law sees one row per run)."""

from __future__ import annotations

import numpy as np

from mrrsim.control.workspace import as_slice
from mrrsim.sim.sensors import RowEncoders


class ControllerGroups:
    """The runs' controllers and encoders, by group; ``group_of``/``row_of`` place each run."""

    def __init__(self, runs) -> None:
        groups: dict[int, list[int]] = {}
        for i, run in enumerate(runs):
            groups.setdefault(id(run.controller), []).append(i)
        self.members = [as_slice(np.array(g)) for g in groups.values()]
        self.controllers = [runs[g[0]].controller for g in groups.values()]
        self.sensors = [RowEncoders([runs[i].encoder for i in g]) for g in groups.values()]
        self.sizes = [len(g) for g in groups.values()]
        self.row_of = np.empty(len(runs), dtype=np.intp)
        self.group_of = np.empty(len(runs), dtype=np.intp)
        for g, rows in enumerate(groups.values()):
            self.group_of[rows], self.row_of[rows] = g, np.arange(len(rows))

    def __len__(self) -> int:
        return len(self.controllers)

    def start(self, qpos: np.ndarray, qvel: np.ndarray, qadr, dadr) -> None:
        """Put every run on its reference at t = 0 (state written into ``qpos``/``qvel``)."""
        for controller, rows in zip(self.controllers, self.members):
            q0, qd0 = controller.reference(0.0)
            qpos[rows, qadr], qvel[rows, dadr] = q0, qd0

    def reset(self, q: np.ndarray, observer=None) -> None:
        """Reset each controller on the angles its encoders measure at t = 0, and the
        ``observer`` (:class:`~mrrsim.sim.observer.RateObserver`, if any) of its runs there: a
        group's runs share one rate estimator, so they are all observed or none."""
        self.observer = observer
        self.observed = [None if observer is None else observer.own(rows) for rows in self.members]
        for controller, rows, sense, own in zip(self.controllers, self.members, self.sensors, self.observed):
            q_meas = sense(q[rows])
            controller.reset(q_meas)
            if own is not None:
                observer.start(own, np.broadcast_to(controller.reference(0.0)[1], q_meas.shape))

    def step(self, k: int, t: float, q: np.ndarray, commands: np.ndarray, record) -> None:
        """Tick k: each group's torque for the angles ``q`` (runs, J) into ``commands``, a group
        of observed runs given its observer's rates; ``record(g, k, rows, q_meas, controller)``
        receives what each group measured and computed."""
        groups = zip(self.controllers, self.members, self.sensors, self.observed)
        for g, (controller, rows, sense, own) in enumerate(groups):
            q_meas = sense(q[rows])
            rate = None if own is None else self.observer.correct(own, q_meas)
            commands[rows] = controller.step(t, q_meas, rate)
            record(g, k, rows, q_meas, controller)

    def row_parts(self, run: int) -> frozenset[str] | None:
        """The internals that mean something for ``run`` (None: all its group reports)."""
        return self.controllers[self.group_of[run]].row_parts(int(self.row_of[run]))
