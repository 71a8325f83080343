"""From an :class:`~mrrsim.config.experiment.ExperimentConfig` to robots, controllers and runs."""

from __future__ import annotations

import json
import logging
import math
from typing import Hashable, Sequence

import numpy as np

from mrrsim.config import standard_robot
from mrrsim.config.experiment import (
    Controller,
    ExperimentConfig,
    MultiSineReference,
    PointToPointReference,
    Reference,
    SineReference,
)
from mrrsim.control import (
    ControlLaw,
    ControllerRow,
    MultiSine,
    PointToPoint,
    Stack,
    TrackingController,
    controller_type,
    sine,
)
from mrrsim.control import Reference as ReferenceTrajectory
from mrrsim.control.schema import per_joint
from mrrsim.robot import RobotDescription
from mrrsim.sim import Disturbance, Encoder, LoopSettings, PayloadChange, Run

log = logging.getLogger(__name__)


def robot_description(item: str | RobotDescription) -> RobotDescription:
    return standard_robot(item) if isinstance(item, str) else item


def reference(cfg: Reference, n_joints: int) -> ReferenceTrajectory:
    """The reference trajectory in radians."""
    if isinstance(cfg, SineReference):
        return sine(math.radians(cfg.amplitude_deg), cfg.frequency_hz, n_joints)
    if isinstance(cfg, MultiSineReference):
        comps = cfg.components
        return MultiSine(
            np.radians([per_joint(c.amplitude_deg, n_joints, "reference.components.amplitude_deg") for c in comps]),
            np.array([per_joint(c.frequency_hz, n_joints, "reference.components.frequency_hz") for c in comps]),
            np.radians([per_joint(c.phase_deg, n_joints, "reference.components.phase_deg") for c in comps]),
            np.radians(per_joint(cfg.offset_deg, n_joints, "reference.offset_deg")),
        )
    assert isinstance(cfg, PointToPointReference)
    return PointToPoint(
        np.radians(per_joint(cfg.start_deg, n_joints, "reference.start_deg")),
        np.radians(per_joint(cfg.goal_deg, n_joints, "reference.goal_deg")),
        cfg.move_duration,
        cfg.start_time,
    )


def control_law(cfg: Controller, config: ExperimentConfig, n_joints: int) -> ControlLaw:
    """The law of one controller entry alone, with its tuning (the shared block and its own keys)."""
    return controller_type(cfg.type).build([ControllerRow(cfg, cfg.tuned(config.tuning))], n_joints)


def loop_settings(config: ExperimentConfig) -> LoopSettings:
    s = config.sim
    return LoopSettings(
        duration=s.duration,
        physics_dt=s.physics_dt,
        control_period=s.control_period,
        delay_ticks=s.delay_ticks,
        q_limit=None if s.q_limit_deg is None else math.radians(s.q_limit_deg),
        qd_limit=None if s.qd_limit_deg_s is None else math.radians(s.qd_limit_deg_s),
    )


def _tracking_key(config: ExperimentConfig) -> str:
    """What the runs of one :class:`TrackingController` share: the reference, the control period
    and the rate filter. Runs of configs with equal keys (the points of a sweep, say) share one."""
    shared = [config.reference.model_dump(), config.sim.control_period, config.sensor.rate_filter_hz]
    return json.dumps(shared, sort_keys=True)


def _stacked_law(rows: list[ControllerRow], n_joints: int, told: set[str]) -> ControlLaw:
    """One law for the rows of a tracking group: controllers whose types share a builder and
    whose stack keys are equal stack into one law; a :class:`Stack` joins the laws. A type that
    cannot stack gets a law per run, and the log says so once per controller (``told``)."""
    members: dict[Hashable, list[int]] = {}
    for i, row in enumerate(rows):
        kind = controller_type(row.config.type)
        if kind.stack_key is None:
            members[("alone", i)] = [i]
            if row.config.name not in told:
                told.add(row.config.name)
                log.info("controller %r (%s) does not stack: one law per run", row.config.name, kind.name)
        else:
            members.setdefault((kind.build, kind.stack_key(row)), []).append(i)
    laws = [
        (controller_type(rows[i[0]].config.type).build([rows[j] for j in i], n_joints), i) for i in members.values()
    ]
    return laws[0][0] if len(laws) == 1 else Stack(laws)


def runs(parts: Sequence[tuple[ExperimentConfig, list[int]]], n_joints: int) -> list[Run]:
    """One seeded run per robot × controller of every (config, robot indices) part, ordered part
    by part and robot by robot; the robots of all parts share one model structure. Runs whose
    configs share a reference, control period and rate filter share one
    :class:`TrackingController`, and their controllers one stacked law (:func:`_stacked_law`),
    so that they cost one vectorised call per tick."""
    planned = []  # (config, its tracking key, its disturbances, its payload changes, r_index, c_index) per run
    for config, robot_indices in parts:
        for d in config.disturbances:
            if d.joint > n_joints:
                raise ValueError(f"disturbances: joint {d.joint} does not exist on a {n_joints}-joint robot")
        disturbances = tuple(
            Disturbance(d.kind, d.joint - 1, d.magnitude, d.start, d.frequency_hz) for d in config.disturbances
        )
        changes = tuple(PayloadChange(c.time, c.mass) for c in config.payload_changes)
        common = (config, _tracking_key(config), disturbances, changes)
        planned += [(*common, r, c) for r in robot_indices for c in range(len(config.controllers))]
    groups: dict[str, list[ControllerRow]] = {}
    first: dict[str, ExperimentConfig] = {}
    for config, key, _, _, _, c in planned:
        cfg = config.controllers[c]
        groups.setdefault(key, []).append(ControllerRow(cfg, cfg.tuned(config.tuning)))
        first.setdefault(key, config)
    told: set[str] = set()
    shared = {
        key: TrackingController(
            _stacked_law(rows, n_joints, told),
            reference(first[key].reference, n_joints),
            first[key].sim.control_period,
            first[key].sensor.rate_filter_hz,
        )
        for key, rows in groups.items()
    }
    out = []
    for config, key, disturbances, changes, r_index, c_index in planned:
        sensor_seed, disturbance_seed = np.random.SeedSequence([config.seed, r_index, c_index]).spawn(2)
        encoder = Encoder(
            config.sensor.encoder_counts_per_rev,
            math.radians(config.sensor.noise_std_deg),
            np.random.default_rng(sensor_seed),
        )
        out.append(Run(shared[key], encoder, np.random.default_rng(disturbance_seed), disturbances, changes))
    return out
