"""The recording sink interface and its registry: a run's blocks go to every sink the config names.

A sink writes one run into one file. It is opened by its registered ``open(path, header)``, is
given the run block by block (:class:`Block`: the ticks' times, their channel groups and the link
poses, all computed before it sees them), and is closed once with how the run ended
(:class:`RunEnd`). mrrsim's own sinks are ``mcap`` (:mod:`mrrsim.record.mcap_file`), ``rerun``
(:mod:`mrrsim.record.rerun_file`) and ``parquet`` (:mod:`mrrsim.record.parquet_file`); a new one
is one module that calls :func:`register_sink`, imported before the config is read.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable, Protocol

import numpy as np

from mrrsim.record.channels import Groups
from mrrsim.frames import LinkFrames, LinkPoses
from mrrsim.registry import Registry


@dataclasses.dataclass(frozen=True)
class RunHeader:
    """What a sink knows of its run when it opens."""

    name: str
    """Human name of the run, e.g. ``parallel / PD``."""
    recording_id: str
    """Stable id of the run across files, e.g. ``<run directory>/parallel__pd``."""
    metadata: dict[str, dict[str, str]]
    """Named string records: ``run`` (robot, controller, control period, experiment), ``config``
    (the resolved config as JSON), ``versions``."""
    frames: LinkFrames
    """The robot's link frames and the geoms they carry."""
    look_target: np.ndarray
    """Where a 3D view should look: the first joint at rest, m (world frame)."""
    extent: float
    """Size of the robot, m (MuJoCo's ``model.stat.extent``)."""
    joints: tuple[str, ...] = ()
    """The controlled joints' labels in control order (``joint1``, or a file's joint name:
    :func:`~mrrsim.robot.readout.joint_label`); empty: ``joint<j>`` from 1."""


@dataclasses.dataclass(frozen=True)
class Block:
    """Consecutive ticks of a run: times ``t`` (T,), s; channel groups (:mod:`mrrsim.record.channels`);
    link poses at every ``pose_decimation``-th tick of the run among them."""

    t: np.ndarray
    """The ticks' times (T,), s."""
    groups: Groups
    """The channel groups (:mod:`mrrsim.record.channels`): per series, its values at each tick."""
    poses: LinkPoses
    """The link poses at the block's pose ticks."""


@dataclasses.dataclass(frozen=True)
class RunEnd:
    """How a run ended: whether it reached its duration, ticks recorded, why it stopped early."""

    complete: bool
    """Whether the run reached its duration."""
    ticks: int
    """The ticks recorded."""
    failure: str | None
    """None, or why the run stopped early."""


class Sink(Protocol):
    """One run's file, written block by block."""

    path: Path

    def write(self, block: Block) -> None:
        """Append a block of ticks, in time order, after the ones written before.

        Parameters
        ----------
        block
            The next ticks.
        """

    def close(self, end: RunEnd) -> None:
        """Record how the run ended and finish the file; idempotent.

        Parameters
        ----------
        end
            How the run ended.
        """


Opener = Callable[[Path, RunHeader], Sink]


@dataclasses.dataclass(frozen=True)
class SinkType:
    """A registered sink: its file suffix, how to open one, and how to read back the ticks' times
    with the format's own library (the contract test's check that every tick is in the file)."""

    name: str
    suffix: str
    open: Opener
    read_times: Callable[[Path], np.ndarray]
    bytes_per_tick: float
    """About how many bytes the file takes per control tick and joint: what a run's check of the
    free space before it starts assumes."""


SINKS: Registry[SinkType] = Registry("recording sink")


def register_sink(
    name: str, suffix: str, open: Opener, read_times: Callable[[Path], np.ndarray], bytes_per_tick: float
) -> SinkType:
    """Make ``name`` usable in ``record.sinks``; a run's file is ``<robot>__<controller><suffix>``,
    of about ``bytes_per_tick`` bytes per control tick and joint.

    Parameters
    ----------
    name
        The sink's name in ``record.sinks``.
    suffix
        Its files' suffix (``.mcap``).
    open
        ``open(path, header) -> Sink``: a run's file, opened.
    read_times
        The tick times (s) a finished file holds, for checks.
    bytes_per_tick
        About how many bytes a file takes per control tick and joint (for the free-space check).
    """
    if name in SINKS:
        raise ValueError(f"recording sink {name!r} is registered already")
    if not suffix.startswith(".") or any(s.suffix == suffix for s in SINKS.values()):
        raise ValueError(f"sink {name!r}: suffix {suffix!r} must start with '.' and be unused")
    if not bytes_per_tick > 0:
        raise ValueError(f"sink {name!r}: bytes_per_tick must be > 0, got {bytes_per_tick}")
    return SINKS.register(name, SinkType(name, suffix, open, read_times, bytes_per_tick))


def sink_type(name: str) -> SinkType:
    """The registered sink ``name``, or an error that lists the registered ones.

    Parameters
    ----------
    name
        The sink's name.
    """
    return SINKS.resolve(name)
