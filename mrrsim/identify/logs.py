"""Logged joint data, as a real robot logs it: time, measured joint angles, applied torques, and
joint rates where the log has them.

Four formats, chosen by the file:

- an mrrsim MCAP recording (``.mcap`` with mrrsim's run metadata): ``q_meas`` and ``tau``;
- an mrrsim Parquet recording (``.parquet``): the columns ``joint_state.q_meas.<joint>`` and
  ``control.tau.<joint>``, ``<joint>`` the robot's joint label (``joint<j>`` in recordings made
  before mrrsim named a file robot's columns by its joints);
- a CSV (``.csv``) with a header: ``t`` (s), and per joint ``q_<joint>`` (rad), ``tau_<joint>``
  (N·m, joint side) and optionally ``qd_<joint>`` (rad/s), ``<joint>`` being the robot's joint
  label (``joint1``, or the file's joint name);
- a ROS 2 bag in MCAP (``.mcap`` with ``sensor_msgs/msg/JointState`` messages, CDR-encoded),
  decoded with ``mcap-ros2-support``, no ROS install needed: ``position``, ``effort`` and
  ``velocity`` (when filled), matched to the robot's joints by name.

mrrsim's recordings also hold the simulator's true ``q`` and ``qd``; nothing here reads them.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np

JOINT_STATE = "sensor_msgs/msg/JointState"


class LogError(ValueError):
    """A log that cannot be read, or that lacks a joint the robot has."""


@dataclasses.dataclass(frozen=True)
class JointLog:
    """One recording: ``t`` (T,), s; ``q`` (T, J) measured angles, rad; ``tau`` (T, J) applied
    joint-side torques, N·m, each held until the next sample; ``qd`` (T, J) rad/s or None."""

    source: str
    """Where the log came from (its file, and topic)."""
    t: np.ndarray
    """Sample times (T,), s."""
    q: np.ndarray
    """Measured angles (T, J), rad."""
    tau: np.ndarray
    """Applied joint-side torques (T, J), N·m, each held until the next sample."""
    qd: np.ndarray | None = None
    """Measured rates (T, J), rad/s, or None."""

    def __post_init__(self) -> None:
        if len(self.t) < 3 or not np.all(np.diff(self.t) > 0):
            raise LogError(f"{self.source}: needs at least 3 samples at increasing times")
        for name in ("q", "tau") + (("qd",) if self.qd is not None else ()):
            values = getattr(self, name)
            if values.shape != (len(self.t), self.q.shape[1]) or not np.all(np.isfinite(values)):
                raise LogError(f"{self.source}: {name} must be finite, one row per sample and a column per joint")


def read_log(path: Path, joints: list[str], topic: str | None = None) -> JointLog:
    """The log at ``path`` for a robot whose joints are labelled ``joints`` (in control order).

    Parameters
    ----------
    path
        A CSV, Parquet, mrrsim MCAP file or ROS 2 bag.
    joints
        The controlled joints' labels, in control order.
    topic
        A ROS 2 bag's ``JointState`` topic; None: the only one.
    """
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such recording")
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return _csv(path, joints)
    if suffix == ".parquet":
        return _parquet(path, joints)
    if suffix == ".mcap":
        return _ros2(path, joints, topic) if _is_ros2(path) else _mrrsim_mcap(path, joints)
    raise LogError(f"{path}: unknown recording format {suffix!r} (expected .mcap, .parquet or .csv)")


def _checked_width(source: str, width: int, joints: list[str]) -> None:
    if width != len(joints):
        raise LogError(f"{source}: holds {width} joints, the robot has {len(joints)} ({', '.join(joints)})")


def _mrrsim_mcap(path: Path, joints: list[str]) -> JointLog:
    from mrrsim.record.reader import read_run

    trace = read_run(path).trace
    _checked_width(str(path), trace.q_meas.shape[1], joints)
    return JointLog(str(path), trace.t, trace.q_meas, trace.tau)


def _parquet(path: Path, joints: list[str]) -> JointLog:
    import pyarrow.parquet as pq

    names = set(pq.read_schema(path).names)
    width = sum(1 for n in names if n.startswith("joint_state.q_meas.") and n.count(".") == 2)
    _checked_width(str(path), width, joints)
    labels = joints if all(f"joint_state.q_meas.{j}" in names for j in joints) else [f"joint{j + 1}" for j in range(width)]
    wanted = ["joint_state.t"] + [f"{g}.{label}" for g in ("joint_state.q_meas", "control.tau") for label in labels]
    if not set(wanted) <= names:
        raise LogError(f"{path}: not an mrrsim recording of this robot's joints ({', '.join(joints)})")
    table = pq.read_table(path, columns=wanted)
    column = lambda name: table.column(name).to_numpy()  # noqa: E731
    return JointLog(
        str(path),
        column("joint_state.t"),
        np.column_stack([column(f"joint_state.q_meas.{label}") for label in labels]),
        np.column_stack([column(f"control.tau.{label}") for label in labels]),
    )


def _csv(path: Path, joints: list[str]) -> JointLog:
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = [h.strip() for h in next(reader, [])]
        rows = [row for row in reader if row]
    try:
        data = np.array(rows, dtype=float)
    except ValueError:
        raise LogError(f"{path}: every row must be numbers under the header") from None
    where = {name: i for i, name in enumerate(header)}
    needed = ["t"] + [f"{kind}_{j}" for kind in ("q", "tau") for j in joints]
    missing = [n for n in needed if n not in where]
    if missing:
        raise LogError(f"{path}: missing column(s) {', '.join(missing)} (columns: t, q_<joint>, tau_<joint>, optional qd_<joint>)")
    take = lambda kind: np.column_stack([data[:, where[f"{kind}_{j}"]] for j in joints])  # noqa: E731
    qd = take("qd") if all(f"qd_{j}" in where for j in joints) else None
    return JointLog(str(path), data[:, where["t"]], take("q"), take("tau"), qd)


def _is_ros2(path: Path) -> bool:
    from mcap.reader import make_reader

    with path.open("rb") as handle:
        summary = make_reader(handle).get_summary()
    return summary is not None and any(s.name == JOINT_STATE for s in summary.schemas.values())


def _ros2(path: Path, joints: list[str], topic: str | None) -> JointLog:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    t, q, qd, tau = [], [], [], []
    with path.open("rb") as handle:
        reader = make_reader(handle, decoder_factories=[DecoderFactory()])
        for schema, channel, message, ros in reader.iter_decoded_messages(topics=[topic] if topic else None):
            if schema.name != JOINT_STATE:
                continue
            index = {name: i for i, name in enumerate(ros.name)}
            missing = [j for j in joints if j not in index]
            if missing:
                raise LogError(f"{path}: {channel.topic} has no joint {missing[0]!r} (it has {list(ros.name)})")
            order = [index[j] for j in joints]
            if len(ros.effort) != len(ros.name):
                raise LogError(f"{path}: {channel.topic} messages carry no effort, so there is no torque to replay")
            t.append(ros.header.stamp.sec + 1e-9 * ros.header.stamp.nanosec)
            q.append([ros.position[i] for i in order])
            tau.append([ros.effort[i] for i in order])
            qd.append([ros.velocity[i] for i in order] if len(ros.velocity) == len(ros.name) else None)
    if not t:
        raise LogError(f"{path}: no {JOINT_STATE} messages" + (f" on {topic}" if topic else ""))
    rates = None if any(v is None for v in qd) else np.array(qd)
    return JointLog(str(path), np.array(t), np.array(q), np.array(tau), rates)
