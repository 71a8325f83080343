"""One run's Rerun recording (``.rrd``), written in bulk columns as the run goes.

Each run gets its own file holding one recording (application ``mrrsim``, recording id naming
the run), so that an interrupted run closes its own file and ``rerun a.rrd b.rrd …`` opens any
set of runs side by side. On the ``sim_time`` timeline (s), per joint ``j``:

- ``/joint{j}/position``: q, q_d, q_meas (rad); ``/joint{j}/rate``: q̇, q̇_d (rad/s);
- ``/joint{j}/error``: e (rad); ``/joint{j}/error_rate``: ė (rad/s);
- ``/joint{j}/torque``: τ applied, τ commanded, τ_d and the parts u_PD, u_Fuzzy, … (N·m);
- ``/joint{j}/controller``: the controller's scalar internals (its e, ė, q̇ estimate, normalised
  inputs, r); ``/joint{j}/f_lower``, ``/joint{j}/f_upper``, ``/joint{j}/theta``: one series per rule
  or parameter;
- ``/robot``: the MJCF geoms drawn as boxes, cylinders, capsules and ellipsoids under their link
  frames ``/robot/<link>``, whose transforms are sent every ``pose_decimation`` ticks.

A default blueprint lays out the 3D robot beside per-joint plots of q against q_d, e and τ.
Everything is sent with ``send_columns``: one call per entity per block of ticks.
"""

from __future__ import annotations

import errno
import os
import threading
from pathlib import Path

# Rerun's file writer reports a failed write (a full disk) on stderr from Rust, a few lines per
# file, and then stops; the sink reports it itself, once, from the flush that fails. Unless the
# user set RUST_LOG, those two modules' lines are off (read when the bindings first load).
os.environ.setdefault("RUST_LOG", "warn,re_log_encoding::rrd=off,re_sdk::recording_stream=off")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402

from mrrsim.record.channels import Groups  # noqa: E402
from mrrsim.record.sinks import Block, RunEnd, RunHeader, register_sink  # noqa: E402
from mrrsim.frames import LinkFrames  # noqa: E402

TIMELINE = "sim_time"
APPLICATION = "mrrsim"
_PLOTS = {"position": ("q", "q_d", "q_meas"), "rate": ("qd", "qd_d"), "error": ("e",), "error_rate": ("e_dot",)}


def entity_series(groups: Groups) -> dict[str, tuple[list[str], np.ndarray]]:
    """Entity (below ``/joint{j}``) -> (series names, values (T, J, S)) for one block's groups."""
    state, control, internals = groups["joint_state"], groups["control"], groups["controller"]
    out = {plot: (list(names), np.stack([state[n] for n in names], axis=-1)) for plot, names in _PLOTS.items()}
    out["torque"] = (list(control), np.stack(list(control.values()), axis=-1))
    scalars = {k: v for k, v in internals.items() if v.ndim == 2}
    if scalars:
        out["controller"] = (list(scalars), np.stack(list(scalars.values()), axis=-1))
    for name, v in internals.items():
        if v.ndim > 2:
            flat = v.reshape(len(v), v.shape[1], -1)
            out[name] = ([f"{name}[{i}]" for i in range(flat.shape[2])], flat)
    return out


#: Where the default 3D view's camera sits, in units of the robot's extent from its first joint,
#: off its front-right and above, far enough that the arm stays in view over its whole swing.
EYE_OFFSET = np.array([2.0, -2.0, 1.6])


def blueprint(n_joints: int, look_target: np.ndarray, extent: float) -> rrb.Blueprint:
    """The 3D robot on the left, its camera aimed at ``look_target`` (the first joint, m) from
    ``EYE_OFFSET`` × ``extent`` (m, MuJoCo's model extent); per joint on the right, q against q_d, e
    and the torques, and in tabs Θ and the lower and upper firing strengths (empty for a controller
    without them); the time panel on ``sim_time``. Values are SI as recorded (rad, N·m): the
    recording is the Trace, exactly; the figures show degrees."""
    columns = [
        rrb.Vertical(
            rrb.TimeSeriesView(origin=f"/joint{j}/position", name=f"joint {j}: q, q_d (rad)"),
            rrb.TimeSeriesView(origin=f"/joint{j}/error", name=f"joint {j}: e (rad)"),
            rrb.TimeSeriesView(origin=f"/joint{j}/torque", name=f"joint {j}: τ and its parts (N·m)"),
            rrb.Tabs(
                rrb.TimeSeriesView(origin=f"/joint{j}/theta", name=f"joint {j}: Θ"),
                rrb.TimeSeriesView(origin=f"/joint{j}/f_lower", name=f"joint {j}: lower firing"),
                rrb.TimeSeriesView(origin=f"/joint{j}/f_upper", name=f"joint {j}: upper firing"),
            ),
        )
        for j in range(1, n_joints + 1)
    ]
    eye = rrb.EyeControls3D(position=np.asarray(look_target) + EYE_OFFSET * extent, look_target=look_target)
    robot = rrb.Spatial3DView(origin="/robot", name="robot", eye_controls=eye)
    return rrb.Blueprint(
        rrb.Horizontal(robot, rrb.Horizontal(*columns), column_shares=[2, 3]), rrb.TimePanel(timeline=TIMELINE)
    )


def _xyzw(wxyz: np.ndarray) -> np.ndarray:
    return np.roll(wxyz, -1, axis=-1)


def _log_geoms(rec: rr.RecordingStream, frames: LinkFrames) -> None:
    """The MJCF geoms, static, each under its link frame (mesh and plane geoms are not drawn)."""
    rec.log("/robot", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for geom in frames.geoms:
        path = f"/robot/{geom.link}/{geom.name.replace('/', '_')}"
        size, colors = geom.size, [np.round(geom.rgba * 255).astype(np.uint8)]
        if geom.type == mujoco.mjtGeom.mjGEOM_BOX:
            shape = rr.Boxes3D(half_sizes=[size], colors=colors, fill_mode="solid")
        elif geom.type == mujoco.mjtGeom.mjGEOM_CYLINDER:  # both centred, along z
            shape = rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=colors, fill_mode="solid")
        elif geom.type == mujoco.mjtGeom.mjGEOM_CAPSULE:  # Rerun's runs from 0 to length along z
            shape = rr.Capsules3D(
                lengths=[2 * size[1]],
                radii=[size[0]],
                translations=[[0, 0, -size[1]]],
                colors=colors,
                fill_mode="solid",
            )
        elif geom.type in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_ELLIPSOID):
            half = [size[0]] * 3 if geom.type == mujoco.mjtGeom.mjGEOM_SPHERE else size
            shape = rr.Ellipsoids3D(half_sizes=[half], colors=colors, fill_mode="solid")
        else:
            continue
        rec.log(path, rr.Transform3D(translation=geom.pos, quaternion=_xyzw(geom.quat)), static=True)
        rec.log(path, shape, static=True)


#: Seconds a flush may wait for the file: a block takes milliseconds, but on a full disk a flush
#: can wait for a file writer that has stopped, forever.
FLUSH_TIMEOUT = 10.0


class RerunSink:
    """Streams one run's blocks into ``path`` as the recording ``header.recording_id``.

    Each block is flushed to the file; a write that fails raises OSError naming the file."""

    def __init__(self, path: Path, header: RunHeader) -> None:
        self.path, self.frames = Path(path), header.frames
        self.rec = rr.RecordingStream(APPLICATION, recording_id=header.recording_id, send_properties=False)
        layout = blueprint(len(self.frames.names), header.look_target, header.extent)
        self.rec.save(self.path, default_blueprint=layout)
        self.rec.send_recording_name(header.name)
        _log_geoms(self.rec, self.frames)
        self.named: set[str] = set()
        self.closed = False

    def write(self, block: Block) -> None:
        """Append a block's channel groups and link poses, one ``send_columns`` per entity."""
        send, time = self.rec.send_columns, [rr.TimeColumn(TIMELINE, duration=block.t)]
        poses = block.poses
        for entity, (names, values) in entity_series(block.groups).items():
            for j in range(values.shape[1]):
                path = f"/joint{j + 1}/{entity}"
                if path not in self.named:
                    self.rec.log(path, rr.SeriesLines(names=names), static=True)
                    self.named.add(path)
                column = values[:, j, 0] if values.shape[2] == 1 else values[:, j]
                send(path, indexes=time, columns=rr.Scalars.columns(scalars=column))
        if len(poses.t):
            posed = [rr.TimeColumn(TIMELINE, duration=poses.t)]
            for i, link in enumerate(self.frames.names):
                send(
                    f"/robot/{link}",
                    indexes=posed,
                    columns=rr.Transform3D.columns(translation=poses.pos[:, i], quaternion=_xyzw(poses.quat[:, i])),
                )
        try:
            self._flush()
        except OSError:
            self.closed = True
            self._disconnect()
            raise

    def _flush(self) -> None:
        """Block until everything sent is in the file; OSError if Rerun's file writer has stopped,
        or has not written it within :data:`FLUSH_TIMEOUT`."""
        try:
            self.rec.flush(timeout_sec=FLUSH_TIMEOUT)
        except RuntimeError as err:
            raise OSError(
                errno.EIO, f"Rerun's file writer stopped ({err}; is the disk full?)", str(self.path)
            ) from None

    def close(self, end: RunEnd) -> None:
        """Record whether the run completed, flush and close the file; idempotent."""
        if self.closed:
            return
        self.closed = True
        record = {"complete": end.complete, "ticks": end.ticks, "failure": end.failure or ""}
        self.rec.send_property("end", rr.AnyValues(**record))
        try:
            self._flush()
        finally:
            self._disconnect()

    def _disconnect(self) -> None:
        """Close the file: Rerun writes its footer. On a full disk Rerun's disconnect can wait for
        its stopped file writer forever, so it runs on a thread of its own, waited for at most
        :data:`FLUSH_TIMEOUT`; OSError if it did not finish (the file then lacks its footer). Rerun's
        own shutdown at the process's exit would wait for that writer too, and hold the process for
        ever after the run has finished: it is unregistered then, as Rerun offers."""
        closing = threading.Thread(target=self.rec.disconnect, name=f"close {self.path.name}", daemon=True)
        closing.start()
        closing.join(FLUSH_TIMEOUT)
        if closing.is_alive():
            rr.unregister_shutdown()
            raise OSError(errno.EIO, "Rerun's file writer did not finish the file (is the disk full?)", str(self.path))


def read_times(path: Path) -> np.ndarray:
    """Times of joint 1's position samples on the ``sim_time`` timeline, s, sorted, by Rerun's ``RrdReader``."""
    import rerun.chunk

    chunks = rerun.chunk.RrdReader(path).stream().collect().stream()
    batches = (c.to_record_batch() for c in chunks if c.entity_path == "/joint1/position")
    stamps = [b.column(TIMELINE).cast("int64").to_numpy() for b in batches if TIMELINE in b.schema.names]
    return np.sort(np.concatenate(stamps)) / 1e9 if stamps else np.empty(0)


#: Bytes per tick and joint of the paper suite's most verbose run (IT2 varying: 6.35 MB for 6001
#: ticks of 2 joints), rounded up.
BYTES_PER_TICK = 540

register_sink("rerun", ".rrd", RerunSink, read_times, BYTES_PER_TICK)
