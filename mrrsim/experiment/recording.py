"""Record every run of a suite into its run directory: one file per run and sink of ``record.sinks``.

Files are named ``<robot>__<controller>`` (slugged) with the sink's suffix, e.g.
``parallel__it2_fixed.mcap``. Each file carries the resolved config and versions as metadata, so
that the recordings alone can re-draw the run's figures (``mrrsim plot`` reads the MCAP). The sinks
(:mod:`mrrsim.record.sinks`) write what they are given: the channel groups and the link poses are
computed here, once per block for all of them.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.suite import SuiteBatch, robot_labels
from mrrsim.record import Block, RunEnd, RunHeader, Sink, provenance, sink_type, slug
from mrrsim.record.channels import channel_fields
from mrrsim.record.foxglove_layout import LAYOUT, layout
from mrrsim.record.interrupts import deferred_interrupt
from mrrsim.robot import LinkFrames
from mrrsim.sim import Trace


def layout_json(models: list[mujoco.MjModel]) -> str:
    """The Foxglove layout (:mod:`mrrsim.record.foxglove_layout`) for runs on these robots, as
    JSON: a column per joint of the robot with the most, the camera on that robot's first joint."""
    models = list({id(m): m for m in models}.values())  # the runs on one robot share its model
    frames = [LinkFrames.from_model(m) for m in models]
    k = max(range(len(models)), key=lambda i: len(frames[i].names))
    view = layout(len(frames[k].names), frames[k].rest_position(models[k], 0), float(models[k].stat.extent))
    return json.dumps(view, indent=1) + "\n"


def recording_stem(directory: Path, robot: str, controller: str) -> Path:
    return directory / f"{slug(robot)}__{slug(controller)}"


class RunRecorder:
    """One run's sinks, fed blocks of its Trace; the link poses are computed once for all of them."""

    def __init__(self, model: mujoco.MjModel, stem: Path, header: RunHeader, sinks: list[str], decimation: int) -> None:
        self.model, self.frames, self.decimation = model, header.frames, decimation
        self.sinks: list[Sink] = []
        for name in sinks:
            entry = sink_type(name)
            self.sinks.append(entry.open(Path(f"{stem}{entry.suffix}"), header))
        self.ticks, self.failure = 0, None
        self.t_end = 0.0
        """Time of the last tick recorded, s."""

    def extend(self, trace: Trace) -> None:
        """Append a block of the run's Trace (in time order; empty once the run has stopped)."""
        if trace.failure is not None:
            self.failure = trace.failure
        if not len(trace):
            return
        if self.sinks:
            poses = self.frames.sampled(self.model, trace.t, trace.q, self.ticks, self.decimation)
            block = Block(trace.t, channel_fields(trace), poses)
            for sink in self.sinks:
                sink.write(block)
        self.ticks += len(trace)
        self.t_end = float(trace.t[-1])

    def close(self, complete: bool) -> None:
        """Finish every file, even if one of them fails to close."""
        errors = []
        for sink in self.sinks:
            try:
                sink.close(RunEnd(complete, self.ticks, self.failure))
            except Exception as err:  # noqa: BLE001 - close the others, then report
                errors.append(err)
        if errors:
            raise errors[0]


class SuiteRecorder:
    """Opens a :class:`RunRecorder` per run as its batch first reports, feeds it, closes all.

    Use as ``on_block`` of :func:`~mrrsim.experiment.suite.run_batches`. ``sinks`` are registered
    sink names (default: the config's ``record.sinks``); with none it writes nothing and only keeps
    count of how far each run got.
    """

    def __init__(self, directory: Path, config: ExperimentConfig, sinks: list[str] | None = None) -> None:
        self.directory, self.config = Path(directory), config
        self.sinks = list(config.record.sinks if sinks is None else sinks)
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
                frames = LinkFrames.from_model(model)
                header = RunHeader(
                    name=f"{robot} / {controller}",
                    recording_id=f"{self.directory.name}/{slug(robot)}__{slug(controller)}",
                    metadata=metadata,
                    frames=frames,
                    look_target=frames.rest_position(model, 0),
                    extent=float(model.stat.extent),
                )
                stem = recording_stem(self.directory, robot, controller)
                self.recorders[key] = RunRecorder(model, stem, header, self.sinks, self.config.record.pose_decimation)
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
        return [s.path for r in self.recorders.values() for s in r.sinks]

    def close(self, complete: bool) -> None:
        """Close every run's files; with the ``mcap`` sink, also write ``foxglove_layout.json``."""
        with deferred_interrupt():
            for recorder in self.recorders.values():
                recorder.close(complete)
            if "mcap" in self.sinks and self.recorders:
                (self.directory / LAYOUT).write_text(layout_json([r.model for r in self.recorders.values()]))
