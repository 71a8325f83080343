"""results.json kept current while a suite runs, so that a killed run leaves its metrics so far.

After every block of ticks (``record.block_ticks``), with recording on or off, results.json is
rewritten atomically (:func:`~mrrsim.record.files.write_atomic`): the finished runs' entries as
in a finished suite's, and for every other run ``failed`` with why (still running at the last
checkpoint, or not started) and, once it has run, ``partial``: its metrics so far (the window's
up to the time reached, and the intervals). The document says ``"complete": false`` and, under
``checkpoint``, the simulated time reached. The last write, when the suite ends however it ends,
is the run's results.json.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

from mrrsim.analysis.streaming import StreamingMetrics
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.report import results_document
from mrrsim.experiment.suite import RunResult, SuiteBatch, robot_labels
from mrrsim.record import provenance
from mrrsim.record.files import write_atomic
from mrrsim.sim import Trace

RESULTS = "results.json"


class Checkpoint:
    """The state of a suite's results as it runs, and results.json written from it.

    Call :meth:`update` with each block (as ``on_block`` of
    :func:`~mrrsim.experiment.suite.run_batches`) and :meth:`finish` with each batch's results.
    A failed write is kept in :attr:`error` (the first one) and does not stop the suite.
    """

    def __init__(self, directory: Path, config: ExperimentConfig) -> None:
        self.path, self.config = Path(directory) / RESULTS, config
        self.labels = robot_labels(config)
        self.provenance = provenance(config.seed)
        self.results: list[RunResult] = []
        self.running: dict[tuple[str, str], StreamingMetrics] = {}
        self.reached: dict[tuple[str, str], float] = {}
        """(robot, controller) -> time of the last tick simulated, s, for every run that started."""
        self.error: str | None = None

    def update(self, batch: SuiteBatch, block: list[Trace], metrics: list[StreamingMetrics]) -> None:
        """A block of the running batch, its metrics already fed it; then results.json."""
        for (r, c), trace, m in zip(batch.pairs, block, metrics):
            key = (self.labels[r], self.config.controllers[c].name)
            self.running[key] = m
            if len(trace):
                self.reached[key] = float(trace.t[-1])
        self.write()

    def finish(self, results: list[RunResult]) -> None:
        """A batch's results, once it has run to its end."""
        self.results += results
        for r in results:
            self.running.pop((r.robot, r.controller), None)

    def simulated(self) -> float:
        """The simulated time the running batch has reached, s (0 before any block)."""
        running = [self.reached[key] for key in self.running if key in self.reached]
        return max(running, default=max(self.reached.values(), default=0.0))

    def document(self, stopped: str | None = None, recorded: bool = False) -> dict[str, Any]:
        """results.json now: ``stopped`` says why the suite ended early (None: it has not, or it
        finished); ``recorded``, whether the recordings hold the runs up to where they stopped."""
        finished = {(r.robot, r.controller) for r in self.results}
        every = itertools.product(self.labels, (c.name for c in self.config.controllers))
        unfinished = {key: self._unfinished(key, stopped, recorded) for key in every if key not in finished}
        complete = stopped is None and not unfinished
        document = results_document(self.config, self.results, complete, unfinished, self.provenance)
        if not complete:
            document["checkpoint"] = {"simulated_s": round(self.simulated(), 9), "stopped": stopped}
        return document

    def _unfinished(self, key: tuple[str, str], stopped: str | None, recorded: bool) -> dict[str, Any]:
        if key not in self.reached:
            return {"failure": f"{stopped} before it started" if stopped else "not started at the last checkpoint"}
        t = self.reached[key]
        if stopped:
            failure = f"{stopped} at t = {t:.2f} s" + ("; recorded up to there" if recorded else "")
        else:
            failure = f"not finished: at t = {t:.2f} s at the last checkpoint (still running, or killed)"
        entry: dict[str, Any] = {"failure": failure}
        m = self.running.get(key)
        if m is not None:
            partial: dict[str, Any] = {"until_s": round(t, 9)}
            try:
                partial.update(m.metrics().as_dict())
            except ValueError:  # no tick in the window yet
                pass
            partial["intervals"] = m.intervals().as_dict()
            entry["partial"] = partial
        return entry

    def write(self, stopped: str | None = None, recorded: bool = False) -> bool:
        """Rewrite results.json atomically; False (and :attr:`error` set, the first time) if it could not be."""
        try:
            write_atomic(self.path, json.dumps(self.document(stopped, recorded), indent=2, ensure_ascii=False) + "\n")
        except OSError as err:
            self.error = self.error or f"{self.path}: {err}"
            return False
        return True
