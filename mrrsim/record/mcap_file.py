"""One run's MCAP file, written as the run goes, readable in Foxglove and by Rerun.

Channels (log time = simulated time from zero, ns; see docs/guide/recording.md, "Time", for why):

- ``/joint_state``, ``/control``, ``/controller``: JSON messages with a JSON Schema, one per
  control tick per group (:mod:`mrrsim.record.channels`), so that Foxglove's Plot panel plots
  paths such as ``/joint_state.q[0]``;
- ``/tf``: ``foxglove.FrameTransforms`` (Protobuf, Foxglove's well-known schema), one message per
  pose time carrying the pose of every link frame in the frame it hangs from (a chain from
  ``world``), every ``pose_decimation`` ticks, which Foxglove's 3D panel and Rerun's MCAP import
  both decode. One message for the whole arm, because a viewer that seeks (Foxglove, Lichtblick)
  fills in each topic's latest message only: with one message per link, only the last link's
  transform would arrive and the arm would be missing until playback ran;
- ``/scene``: one ``foxglove.SceneUpdate`` at time 0, the MJCF's geoms as primitives locked to
  their link frames, so that Foxglove's 3D panel draws the arm.

Metadata records: ``run`` (robot, controller, control period, experiment name), ``config``
(the resolved experiment config as JSON), ``versions`` (mrrsim, mujoco, numpy, Python, git commit,
seed), and, on close, ``end`` (complete or not, ticks, failure). Chunks are zstd-compressed and
the summary section carries statistics (message counts per channel). The writer is Foxglove's
SDK (Rust), because the pure-Python ``mcap`` writer costs several microseconds a message and
would alone exceed the recording budget; ``mcap``'s reader reads the files back.
"""

from __future__ import annotations

import contextlib
import errno
import logging
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Iterator

import foxglove
import numpy as np
import orjson
import mujoco
from foxglove.channels import SceneUpdateChannel
from foxglove.mcap import MCAPWriteOptions
from foxglove.messages import (
    Color,
    CubePrimitive,
    CylinderPrimitive,
    FrameTransforms,
    Pose,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    SpherePrimitive,
    Timestamp,
    Vector3,
)
from mcap.reader import make_reader

from mrrsim.record import frame_transforms
from mrrsim.record.channels import VECTOR, json_schema
from mrrsim.record.sinks import Block, RunEnd, RunHeader, register_sink
from mrrsim.frames import BASE, LinkFrames, LinkPoses, rotate

TOPICS = {"joint_state": "/joint_state", "control": "/control", "controller": "/controller"}
TF_TOPIC = "/tf"
SCENE_TOPIC = "/scene"
WORLD = "world"


def _json_messages(fields: dict[str, np.ndarray]) -> list[bytes]:
    """One JSON object per tick, with each series encoded for the whole block in one orjson call.

    orjson writes each float64 as the shortest repr that round-trips, so values read back
    exactly; NaN and ±inf, which JSON cannot hold, become null. The block's nested array is cut
    into its per-tick elements at the separators between them (``,`` for a scalar per tick,
    ``],[`` for a vector, ``]],[[`` for a matrix), which no number contains, and the elements are
    spliced into a per-tick template: no Python float is ever made. A matrix (joints × entries)
    is written as per-joint objects ``[{"values": [...]}, ...]``, which Foxglove can parse.
    """
    if not len(next(iter(fields.values()))):
        return []
    template, pieces = [], []
    for name, values in fields.items():
        depth = values.ndim - 1  # nesting of one tick's value
        encoded = orjson.dumps(np.ascontiguousarray(values), option=orjson.OPT_SERIALIZE_NUMPY)
        ticks = encoded[depth + 1 : -(depth + 1)].split(b"]" * depth + b"," + b"[" * depth)
        if depth == 2:  # joints × entries: each joint's vector in its own object (channels.VECTOR)
            ticks = [tick.replace(b"],[", _NEXT_VECTOR) for tick in ticks]
            template.append(b'"%s":[{"%s":[%%b]}]' % (name.encode(), VECTOR.encode()))
        else:
            template.append(b'"%s":%s%%b%s' % (name.encode(), b"[" * depth, b"]" * depth))
        pieces.append(ticks)
    line = b"{" + b",".join(template) + b"}"
    return [line % parts for parts in zip(*pieces)]


_NEXT_VECTOR = b']},{"%s":[' % VECTOR.encode()


def _pose(pos: np.ndarray, wxyz: np.ndarray) -> Pose:
    (x, y, z), (w, qx, qy, qz) = pos.tolist(), wxyz.tolist()
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=w))


def scene(frames: LinkFrames) -> SceneUpdate:
    """The MJCF's geoms as Foxglove primitives, one entity per link frame that follows it (the
    geoms fixed to the world in ``world``): a box as a cube, a cylinder as a cylinder, a capsule as
    a cylinder and its two end spheres, a sphere or ellipsoid as a sphere; mesh and plane geoms are
    not drawn (as in the Rerun recording)."""
    geom = mujoco.mjtGeom
    entities: dict[str, dict[str, list]] = {}
    for g in frames.geoms:
        parts = entities.setdefault(g.link, {"cubes": [], "cylinders": [], "spheres": []})
        red, green, blue, alpha = g.rgba.tolist()
        color = Color(r=red, g=green, b=blue, a=alpha)
        size = g.size
        if g.type == geom.mjGEOM_BOX:
            parts["cubes"].append(CubePrimitive(pose=_pose(g.pos, g.quat), size=_vector(2 * size), color=color))
        elif g.type in (geom.mjGEOM_CYLINDER, geom.mjGEOM_CAPSULE):  # along the geom's z, centred
            extent = _vector([2 * size[0], 2 * size[0], 2 * size[1]])
            parts["cylinders"].append(
                CylinderPrimitive(pose=_pose(g.pos, g.quat), size=extent, bottom_scale=1, top_scale=1, color=color)
            )
            if g.type == geom.mjGEOM_CAPSULE:
                axis = rotate(g.quat, np.array([0.0, 0.0, size[1]]))
                for end in (g.pos + axis, g.pos - axis):
                    ball = _vector([2 * size[0]] * 3)
                    parts["spheres"].append(SpherePrimitive(pose=_pose(end, g.quat), size=ball, color=color))
        elif g.type in (geom.mjGEOM_SPHERE, geom.mjGEOM_ELLIPSOID):
            half = [size[0]] * 3 if g.type == geom.mjGEOM_SPHERE else size
            parts["spheres"].append(
                SpherePrimitive(pose=_pose(g.pos, g.quat), size=_vector(2 * np.asarray(half)), color=color)
            )
    return SceneUpdate(
        entities=[
            SceneEntity(
                timestamp=Timestamp(sec=0, nsec=0),
                frame_id=WORLD if link == BASE else link,
                id=f"robot/{link}",
                frame_locked=True,
                **parts,
            )
            for link, parts in entities.items()
        ]
    )


def _vector(values) -> Vector3:
    x, y, z = (float(v) for v in values)
    return Vector3(x=x, y=y, z=z)


class _Collect(logging.Handler):
    """Keeps the SDK's records: the write errors' messages, and any other record to pass on."""

    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.errors: list[str] = []
        self.others: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        message = record.getMessage()
        if "error" in message.lower():
            self.errors.append(message)
        else:
            self.others.append(record)


@contextlib.contextmanager
def _write_errors() -> Iterator[list[str]]:
    """The foxglove SDK's write errors while the block runs, collected instead of printed: it
    neither raises nor stops on a failed write, but logs one warning per message (on the logger
    ``foxglove.log_sink_set``), which on a full disk is a flood of hundreds of thousands. Its
    other records are passed on after the block."""
    handler = _Collect()
    loggers = [logging.getLogger(name) for name in ("foxglove", "foxglove_py")]
    propagate = [logger.propagate for logger in loggers]
    for logger in loggers:
        logger.addHandler(handler)
        logger.propagate = False
    try:
        yield handler.errors
    finally:
        for logger, before in zip(loggers, propagate):
            logger.removeHandler(handler)
            logger.propagate = before
        for record in handler.others:
            logging.getLogger(record.name).handle(record)


def _os_error(path: Path, message: str) -> OSError:
    """An OSError naming ``path`` from the SDK's message: its errno and text where it gives them;
    else the kernel's answer to a probe write beside the file (the SDK wraps some failures, such
    as one inside its compressor, without the OS error), or EIO with the SDK's words."""
    found = re.search(r'code: (\d+),.*?message: "([^"]*)"', message)
    if found:
        return OSError(int(found.group(1)), found.group(2), str(path))
    try:
        with tempfile.TemporaryFile(dir=path.parent) as probe:
            probe.write(b"\0" * 65536)
            probe.flush()
            os.fsync(probe.fileno())
    except OSError as err:
        return OSError(err.errno, f"{err.strerror} ({message})", str(path))
    return OSError(errno.EIO, message, str(path))


class McapSink:
    """Streams one run's blocks into ``path`` (which must not exist).

    Each block ends its chunk and is flushed to the file, so that a killed run's file holds every
    block before the last one in complete chunks (``mrrsim recover`` reads them); a write that
    fails raises OSError naming the file, once, and the sink is then closed."""

    def __init__(self, path: Path, header: RunHeader) -> None:
        self.path, self.frames = Path(path), header.frames
        self.context = foxglove.Context()
        # zstd level 1 on the logging thread: full-precision floats compress poorly, and on the
        # paper suite the default level 3 costs twice the time for files 6 % smaller, while
        # compressing on other threads takes CPU from the physics.
        self.writer = foxglove.open_mcap(
            self.path,
            context=self.context,
            writer_options=MCAPWriteOptions(compression_level=1, compression_threads=0),
        )
        for name, record in header.metadata.items():
            self.writer.write_metadata(name, record)
        self.channels: dict[str, foxglove.Channel] = {}
        # Raw bytes on a channel declared as the SDK's FrameTransformsChannel declares its own
        # (the same schema and encoding), encoded a block at once (mrrsim.record.frame_transforms).
        self.tf = foxglove.Channel(
            TF_TOPIC, schema=FrameTransforms.get_schema(), message_encoding="protobuf", context=self.context
        )
        parents = [WORLD if p < 0 else self.frames.names[p] for p in self.frames.parents]
        self.frame_fields = frame_transforms.frame_fields(list(self.frames.names), parents)
        SceneUpdateChannel(SCENE_TOPIC, context=self.context).log(scene(self.frames), log_time=0)
        self.closed = False

    def _channel(self, group: str, fields: dict[str, np.ndarray]) -> foxglove.Channel:
        channel = self.channels.get(group)
        if channel is None:
            schema = foxglove.Schema(
                name=f"mrrsim.{group}", encoding="jsonschema", data=orjson.dumps(json_schema(group, fields))
            )
            channel = self.channels[group] = foxglove.Channel(
                TOPICS[group], schema=schema, message_encoding="json", context=self.context
            )
        return channel

    def write(self, block: Block) -> None:
        """Append a block's channel groups and link poses in log-time order (tick by tick: each
        group's message, then the tick's link poses), so that the file read in order is in time
        order and its chunks' time ranges do not overlap."""
        groups, poses = block.groups, block.poses
        stamps = np.rint(block.t * 1e9).astype(np.int64).tolist()
        # The channels' Rust side directly: the Python wrapper's checks for dict messages cost a
        # microsecond a message, a tenth of the recording's budget.
        logs = [self._channel(group, fields).base.log for group, fields in groups.items() if fields]
        messages = [_json_messages(fields) for fields in groups.values() if fields]
        pose_times = np.rint(poses.t * 1e9).astype(np.int64)
        transforms, pose_stamps = self._transforms(pose_times, poses), pose_times.tolist()
        tf, p = self.tf.base.log, 0
        with _write_errors() as errors:
            for k, stamp in enumerate(stamps):
                for log, per_tick in zip(logs, messages):
                    log(per_tick[k], stamp, None)
                while p < len(pose_stamps) and pose_stamps[p] <= stamp:
                    tf(transforms[p], pose_stamps[p], None)
                    p += 1
            for q in range(p, len(pose_stamps)):  # poses after the block's last tick (none in practice)
                tf(transforms[q], pose_stamps[q], None)
            try:
                self.writer.flush()
            except RuntimeError as err:
                errors.append(str(err))
        if errors:
            self._abandon()
            raise _os_error(self.path, errors[0])

    def _abandon(self) -> None:
        """Close a file that can no longer be written, quietly (its close fails too)."""
        with _write_errors():
            with contextlib.suppress(RuntimeError):
                self.writer.close()
            self._drop()

    def _drop(self) -> None:
        """Let go of the SDK's writer now, while its errors are collected: dropped later, at the
        interpreter's exit, a writer that failed logs through a Python that is gone, and panics."""
        self.closed = True
        self.writer = self.context = self.tf = None
        self.channels.clear()

    def _transforms(self, stamps: np.ndarray, poses: LinkPoses) -> list[bytes]:
        """Per pose time (``stamps``, ns), one encoded FrameTransforms holding each link frame's
        FrameTransform in its parent frame: a chain that follows the arm (``joint2`` hangs from
        ``joint1``, ``joint1`` from ``world``)."""
        pos, wxyz = self.frames.relative(poses.pos, poses.quat)
        return frame_transforms.encode(stamps, pos, wxyz[..., [1, 2, 3, 0]], self.frame_fields)

    def close(self, end: RunEnd) -> None:
        """Write the ``end`` metadata and finish the file (summary, statistics); idempotent."""
        if self.closed:
            return
        self.closed = True
        record: dict[str, Any] = {"complete": str(end.complete).lower(), "ticks": str(end.ticks)}
        if end.failure is not None:
            record["failure"] = end.failure
        with _write_errors() as errors:
            try:
                self.writer.write_metadata("end", record)
                self.writer.close()
            except RuntimeError as err:
                errors.append(str(err))
            self._drop()
        if errors:
            raise _os_error(self.path, errors[0])


def read_times(path: Path) -> np.ndarray:
    """Log times of the ``/joint_state`` messages, s, by the ``mcap`` reader."""
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        return np.array([m.log_time for _, _, m in reader.iter_messages(topics=[TOPICS["joint_state"]])]) / 1e9


#: Bytes per tick and joint of the paper suite's most verbose run (IT2 varying: 5.40 MB for 6001
#: ticks of 2 joints), rounded up.
BYTES_PER_TICK = 460

register_sink("mcap", ".mcap", McapSink, read_times, BYTES_PER_TICK)
