"""Record every run of a suite into its run directory: one .mcap and one .rrd per run.

Files are named ``<robot>__<controller>`` (slugged), e.g. ``parallel__it2_fixed.mcap``. Each
MCAP carries the resolved config and versions as metadata, so that the recordings alone can
re-draw the run's figures (``mrrsim plot``).
"""

from __future__ import annotations

import json
from pathlib import Path

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.suite import SuiteBatch, robot_labels
from mrrsim.record import provenance, slug
from mrrsim.record.interrupts import deferred_interrupt
from mrrsim.record.run_recorder import RunRecorder
from mrrsim.sim import Trace


def recording_stem(directory: Path, robot: str, controller: str) -> Path:
    return directory / f"{slug(robot)}__{slug(controller)}"


class SuiteRecorder:
    """Opens a :class:`RunRecorder` per run as its batch first reports, feeds it, closes all.

    Use as ``on_block`` of :func:`~mrrsim.experiment.suite.run_batches`. With ``mcap`` and
    ``rerun`` both off it writes nothing and only keeps count of how far each run got.
    """

    def __init__(self, directory: Path, config: ExperimentConfig, mcap: bool = True, rerun: bool = True) -> None:
        self.directory, self.config, self.mcap, self.rerun = Path(directory), config, mcap, rerun
        self.labels = robot_labels(config)
        self.recorders: dict[tuple[str, str], RunRecorder] = {}
        self._config_json = json.dumps(config.model_dump(mode="json", by_alias=True), ensure_ascii=False)
        self._versions = {k: str(v) for k, v in provenance(config.seed).items()}

    def _open(self, batch: SuiteBatch) -> list[RunRecorder]:
        opened = []
        for model, (r_index, c_index) in zip(batch.models, batch.pairs):
            robot, controller = self.labels[r_index], self.config.controllers[c_index].name
            key = (robot, controller)
            if key not in self.recorders:
                metadata = {
                    "run": {
                        "robot": robot,
                        "controller": controller,
                        "control_period_s": repr(self.config.sim.control_period),
                        "experiment": self.config.name,
                    },
                    "config": {"json": self._config_json},
                    "versions": self._versions,
                }
                self.recorders[key] = RunRecorder(
                    model,
                    recording_stem(self.directory, robot, controller),
                    metadata,
                    name=f"{robot} / {controller}",
                    recording_id=f"{self.directory.name}/{slug(robot)}__{slug(controller)}",
                    mcap=self.mcap,
                    rerun=self.rerun,
                    pose_decimation=self.config.record.pose_decimation,
                )
            opened.append(self.recorders[key])
        return opened

    def __call__(self, batch: SuiteBatch, traces: list[Trace]) -> None:
        with deferred_interrupt():  # every run gets the whole block, or none does
            for recorder, trace in zip(self._open(batch), traces):
                recorder.extend(trace)

    def recorded_until(self) -> dict[tuple[str, str], float]:
        """(robot, controller) -> time of the last tick recorded, s, for every run that started."""
        return {key: r.t_end for key, r in self.recorders.items()}

    @property
    def paths(self) -> list[Path]:
        return [p for r in self.recorders.values() for p in r.paths]

    def close(self, complete: bool) -> None:
        with deferred_interrupt():
            for recorder in self.recorders.values():
                recorder.close(complete)
