"""One run's recordings, MCAP and Rerun, fed blocks of its Trace while the loop runs."""

from __future__ import annotations

from pathlib import Path

import mujoco

from mrrsim.record.channels import channel_fields
from mrrsim.record.mcap_file import McapRecorder
from mrrsim.record.poses import LinkFrames, block_poses
from mrrsim.record.rerun_file import RerunRecorder
from mrrsim.sim import Trace


class RunRecorder:
    """Writes ``<stem>.mcap`` and/or ``<stem>.rrd``; the link poses are computed once for both."""

    def __init__(
        self,
        model: mujoco.MjModel,
        stem: Path,
        metadata: dict[str, dict[str, str]],
        name: str,
        recording_id: str,
        mcap: bool = True,
        rerun: bool = True,
        pose_decimation: int = 1,
    ) -> None:
        if pose_decimation < 1:
            raise ValueError(f"pose_decimation must be >= 1, got {pose_decimation}")
        self.model, self.pose_decimation = model, pose_decimation
        self.frames = LinkFrames.from_model(model)
        self.writers: list[McapRecorder | RerunRecorder] = []
        if mcap:
            self.writers.append(McapRecorder(Path(f"{stem}.mcap"), self.frames, metadata))
        if rerun:
            view = (self.frames.rest_position(model, 0), float(model.stat.extent))
            self.writers.append(RerunRecorder(Path(f"{stem}.rrd"), self.frames, recording_id, name, view))
        self.ticks, self.failure = 0, None
        self.t_end = 0.0
        """Time of the last tick recorded, s."""

    @property
    def paths(self) -> list[Path]:
        return [Path(w.path) for w in self.writers]

    def extend(self, trace: Trace) -> None:
        """Append a block of the run's Trace (in time order; empty once the run has stopped)."""
        if trace.failure is not None:
            self.failure = trace.failure
        if not len(trace):
            return
        if self.writers:
            groups = channel_fields(trace)
            poses = block_poses(self.frames, self.model, trace, self.ticks, self.pose_decimation)
            for writer in self.writers:
                writer.extend(trace.t, groups, poses)
        self.ticks += len(trace)
        self.t_end = float(trace.t[-1])

    def close(self, complete: bool) -> None:
        """Finish every file, even if one of them fails to close."""
        errors = []
        for writer in self.writers:
            try:
                writer.close(complete, self.ticks, self.failure)
            except Exception as err:  # noqa: BLE001 - close the others, then report
                errors.append(err)
        if errors:
            raise errors[0]
