"""Record every run of a suite into its run directory: one file per run and sink of ``record.sinks``.

Files are named ``<robot>__<controller>`` (slugged) with the sink's suffix, e.g.
``parallel__it2_fixed.mcap``. Each file carries the resolved config and versions as metadata, so
that the recordings alone can re-draw the run's figures (``mrrsim plot`` reads the MCAP). The sinks
(:mod:`mrrsim.record.sinks`) write what they are given: the channel groups and the link poses are
computed here, once per block for all of them.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import mujoco

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.suite import SuiteBatch, robot_labels
from mrrsim.record import Block, RunEnd, RunHeader, Sink, provenance, sink_type, slug
from mrrsim.record.files import MiB, write_atomic
from mrrsim.record.channels import channel_fields
from mrrsim.record.foxglove_layout import LAYOUT, TORQUE_PARTS, layout
from mrrsim.record.interrupts import deferred_interrupt
from mrrsim.robot import RobotReadout, link_frames
from mrrsim.sim import Trace


def layout_json(models: list[mujoco.MjModel], torque_parts: tuple[str, ...] = TORQUE_PARTS) -> str:
    """The Foxglove layout (:mod:`mrrsim.record.foxglove_layout`) for runs on these robots, as
    JSON: a column per joint of the robot with the most, the camera on that robot's first joint,
    ``torque_parts`` plotted beside τ, every robot's link frames' axes hidden."""
    models = list({id(m): m for m in models}.values())  # the runs on one robot share its model
    frames = [link_frames(m) for m in models]
    k = max(range(len(models)), key=lambda i: len(frames[i].names))
    frame_ids = tuple(dict.fromkeys(name for f in frames for name in f.names))
    view = layout(
        len(frames[k].names),
        frames[k].rest_position(models[k], 0),
        float(models[k].stat.extent),
        torque_parts,
        frame_ids,
    )
    return json.dumps(view, indent=1) + "\n"


def torque_parts(config: ExperimentConfig) -> tuple[str, ...]:
    """The parts of τ the config's controllers report, for the layout: u_PD, u_Fuzzy, and u_e with a compensator."""
    return TORQUE_PARTS + (("u_e",) if any(c.compensated for c in config.controllers) else ())


def recording_stem(directory: Path, robot: str, controller: str) -> Path:
    return directory / f"{slug(robot)}__{slug(controller)}"


#: Room kept free for what a run writes last (the recordings' summaries, results.json, the tables
#: and figures) besides two blocks' worth of recordings: the recording stops before it is used.
RESERVE = 8 * MiB


class RecordingFailed(Exception):
    """A sink could not write its file: ``str`` names the file and the error."""


class RunRecorder:
    """One run's sinks, fed blocks of its Trace; the link poses are computed once for all of them."""

    def __init__(self, model: mujoco.MjModel, stem: Path, header: RunHeader, sinks: list[str], decimation: int) -> None:
        self.model, self.frames, self.decimation = model, header.frames, decimation
        self.sinks: list[Sink] = []
        self.ticks, self.failure = 0, None
        self.torn: list[Path] = []
        """Files left unfinished: a write or the close failed."""
        for name in sinks:
            entry = sink_type(name)
            path = Path(f"{stem}{entry.suffix}")
            try:
                self.sinks.append(entry.open(path, header))
            except (OSError, RuntimeError) as err:
                self.torn.append(path)
                self.close(complete=False)
                raise RecordingFailed(_failure(path, err)) from err

    def extend(self, trace: Trace) -> None:
        """Append a block of the run's Trace (in time order; empty once the run has stopped);
        :class:`RecordingFailed` if a sink cannot write."""
        if trace.failure is not None:
            self.failure = trace.failure
        if not len(trace):
            return
        if self.sinks:
            poses = self.frames.sampled(self.model, trace.t, trace.q, self.ticks, self.decimation)
            block = Block(trace.t, channel_fields(trace), poses)
            for sink in self.sinks:
                try:
                    sink.write(block)
                except (OSError, RuntimeError) as err:
                    self.torn.append(sink.path)
                    raise RecordingFailed(_failure(sink.path, err)) from err
        self.ticks += len(trace)

    def size(self) -> int:
        """Bytes in the run's files now."""
        return sum(s.path.stat().st_size for s in self.sinks if s.path.exists())

    def close(self, complete: bool) -> list[Path]:
        """Finish every file, even if one of them fails to close; those left unfinished."""
        for sink in self.sinks:
            try:
                sink.close(RunEnd(complete, self.ticks, self.failure))
            except (OSError, RuntimeError):
                if sink.path not in self.torn:
                    self.torn.append(sink.path)
        return self.torn


def _failure(path: Path, err: Exception) -> str:
    """What went wrong writing ``path``, in a line."""
    reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
    return f"writing {path} failed: {reason}"


class SuiteRecorder:
    """Opens a :class:`RunRecorder` per run as its batch first reports, feeds it, closes all.

    Call it with each block of :func:`~mrrsim.experiment.suite.run_batches`. ``sinks`` are
    registered sink names (default: the config's ``record.sinks``); with none it writes nothing.

    Recording stops, for every run at once and for good, at the first write that fails (a full
    disk, a file system gone read-only) or as soon as the file system holding the run directory
    has less room than two more blocks of recordings and :data:`RESERVE` need; the files are then
    finished where they can be, and :attr:`stopped` says once what happened. The suite goes on.
    """

    def __init__(self, directory: Path, config: ExperimentConfig, sinks: list[str] | None = None) -> None:
        self.directory, self.config = Path(directory), config
        self.sinks = list(config.record.sinks if sinks is None else sinks)
        self.labels = robot_labels(config)
        self.recorders: dict[tuple[str, str], RunRecorder] = {}
        self._config_json = json.dumps(config.model_dump(mode="json", by_alias=True), ensure_ascii=False)
        self._versions = {k: str(v) for k, v in provenance(config.seed).items()}
        self.stopped: str | None = None
        """None while recording; else, once, why and when recording stopped early."""
        self._bytes = 0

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
                frames = link_frames(model)
                header = RunHeader(
                    name=f"{robot} / {controller}",
                    recording_id=f"{self.directory.name}/{slug(robot)}__{slug(controller)}",
                    metadata=metadata,
                    frames=frames,
                    look_target=frames.rest_position(model, 0),
                    extent=float(model.stat.extent),
                    joints=tuple(j.module for j in RobotReadout.from_model(model).joints),
                )
                stem = recording_stem(self.directory, robot, controller)
                self.recorders[key] = RunRecorder(model, stem, header, self.sinks, self.config.record.pose_decimation)
            opened.append(self.recorders[key])
        return opened

    def __call__(self, batch: SuiteBatch, traces: list[Trace], metrics: object = None) -> None:
        """A block of the batch's runs into their files (a :data:`~mrrsim.experiment.suite.BlockObserver`;
        the metrics are not recorded)."""
        if self.stopped is not None or not self.sinks:
            return
        t = max((float(trace.t[-1]) for trace in traces if len(trace)), default=0.0)
        with deferred_interrupt():  # every run gets the whole block, or none does
            try:
                for recorder, trace in zip(self._open(batch), traces):
                    recorder.extend(trace)
            except RecordingFailed as err:
                free = shutil.disk_usage(self.directory).free / MiB
                self._stop(t, f"{err} ({free:.1f} MiB free on its file system)")
                return
            self._check_room(t)

    def _check_room(self, t: float) -> None:
        """Stop recording if the next two blocks and the reserve may not fit on the file system."""
        size = sum(r.size() for r in self.recorders.values())
        grown, self._bytes = size - self._bytes, size
        free, needed = shutil.disk_usage(self.directory).free, 2 * grown + RESERVE
        if free < needed:
            self._stop(
                t,
                f"{free / MiB:.1f} MiB left on the file system of {self.directory}, less than two more blocks of "
                f"recordings and the reserve for the run's last files need ({needed / MiB:.1f} MiB)",
            )

    def _stop(self, t: float, reason: str) -> None:
        """Stop recording for good: finish every file where it can be, and say so once."""
        torn = self._finish(complete=False)
        self.stopped = f"recording stopped at t = {t:.2f} s: {reason}; " + (
            torn or "every recording is finished up to there"
        )

    def _finish(self, complete: bool) -> str | None:
        """Close every run's files; None, or which could not be finished and what to do."""
        torn = [p.name for r in self.recorders.values() for p in r.close(complete)]
        if not torn:
            return None
        return (
            f"{len(torn)} file(s) could not be finished ({', '.join(torn)}): `mrrsim recover {self.directory}` "
            "finishes the MCAP and Rerun files once there is room"
        )

    @property
    def paths(self) -> list[Path]:
        return [s.path for r in self.recorders.values() for s in r.sinks]

    def close(self, complete: bool) -> None:
        """Close every run's files; with the ``mcap`` sink, also write ``foxglove_layout.json``."""
        with deferred_interrupt():
            if self.stopped is None:
                self.stopped = self._finish(complete)
            if "mcap" in self.sinks and self.recorders:
                try:
                    models = [r.model for r in self.recorders.values()]
                    write_atomic(self.directory / LAYOUT, layout_json(models, torque_parts(self.config)))
                except OSError as err:
                    self.stopped = self.stopped or f"{LAYOUT} could not be written: {err}"
