"""From an :class:`~mrrsim.config.experiment.ExperimentConfig` to robots, controllers and runs."""

from __future__ import annotations

import functools
import logging
import math
from typing import Hashable, NamedTuple, Sequence

import mujoco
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
from mrrsim.control.schema import Sensing, per_joint
from mrrsim.control.rate import RATE_ESTIMATORS, rate_filter
from mrrsim.control.model_terms import needs_of
from mrrsim.robot import ROBOT, FileRobot, RobotDescription, RobotReadout, build
from mrrsim.sim import Encoder, Run
from mrrsim.sim.model_terms import scaled_model

log = logging.getLogger(__name__)


def robot_description(item: str | RobotDescription | FileRobot) -> RobotDescription | FileRobot:
    return standard_robot(item) if isinstance(item, str) else item


@functools.lru_cache(maxsize=256)
def _compiled(description_json: str) -> mujoco.MjModel:
    return build(ROBOT.validate_json(description_json))[0]


def robot_model(item: str | RobotDescription | FileRobot) -> mujoco.MjModel:
    """The compiled model of a config's robot entry, cached per description (the suites of a
    process, and the points of a sweep, share few robots). Shared: callers copy it before
    changing it, as ``simulate`` does."""
    return _compiled(robot_description(item).model_dump_json())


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
    return controller_type(cfg.type).build([controller_row(config, cfg, n_joints)], n_joints)


def _tracking_key(config: ExperimentConfig) -> tuple[str, float, bytes]:
    """What the runs of one :class:`TrackingController` share: the reference, the control period
    and the rate filter. Runs of configs with equal keys (the points of a sweep, say) share one."""
    return config.reference.model_dump_json(), config.sim.control_period, sensing(config).rate.coefficients().tobytes()


def sensing(config: ExperimentConfig) -> Sensing:
    """What the runs of ``config`` measure with: its encoder, noise, control period and rate filter."""
    sensor = config.sensor
    return Sensing(
        math.radians(sensor.noise_std_deg),
        sensor.resolution(),
        rate_filter(sensor.rate, config.sim.control_period, sensor.measurement_std()),
    )


def controller_model(config: ExperimentConfig, cfg: Controller, robot: int, n_joints: int) -> mujoco.MjModel | None:
    """The robot model that controller ``cfg`` holds on robot ``robot`` of ``config``: its ``model:``
    robot (the plant's own by default, as it starts) with its factors; None if its law needs none."""
    if not needs_of(cfg):
        return None
    item = config.robots[robot] if cfg.model.robot is None else cfg.model.robot
    if isinstance(item, dict):
        item = ROBOT.validate_python(item)
    model = scaled_model(robot_model(item), cfg.model.scale)
    joints = RobotReadout.from_model(model).n_joints
    if joints != n_joints:
        raise ValueError(f"controllers[{cfg.name}].model: its robot has {joints} controlled joints, the plant {n_joints}")
    return model


def observer_gains(config: ExperimentConfig) -> tuple[float, float, float] | None:
    """The gains of the run's model-based rate observer (``sensor.rate`` of a model-based kind), or None."""
    rate = config.sensor.rate
    if not RATE_ESTIMATORS.resolve(rate.kind).model_based:
        return None
    return rate.gains(config.sim.control_period, config.sensor.measurement_std())


def controller_row(config: ExperimentConfig, cfg: Controller, n_joints: int) -> ControllerRow:
    """One controller of ``config`` as its builder sees it: its tuning, and what it sizes from the sensing resolved."""
    tuning = cfg.tuned(config.tuning)
    return ControllerRow(cfg.sensed(sensing(config), tuning, n_joints), tuning)


class PlannedRun(NamedTuple):
    """A run and whose it is: the index of its (config, robots) part, its robot and controller."""

    run: Run
    part: int
    robot: int
    controller: int


def _members(rows: list[ControllerRow], told: set[str]) -> list[list[int]]:
    """The rows of a tracking group grouped into laws: controllers whose types share a builder
    and whose stack keys are equal stack into one law. A type that cannot stack gets a law per
    run, and the log says so once per controller (``told``)."""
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
    return list(members.values())


def stacked_law(rows: list[ControllerRow], n_joints: int, told: set[str] | None = None) -> tuple[ControlLaw, list[int]]:
    """One law for a tracking group's controller rows, as the loop runs them: the rows grouped into
    laws (:func:`_members`), each group built into one law over consecutive rows, joined by a
    :class:`Stack`; and the order of ``rows`` the law's rows follow."""
    members = _members(rows, set() if told is None else told)
    built, start = [], 0
    for m in members:
        law = controller_type(rows[m[0]].config.type).build([rows[i] for i in m], n_joints)
        built.append((law, range(start, start + len(m))))
        start += len(m)
    return built[0][0] if len(built) == 1 else Stack(built), [i for m in members for i in m]


def runs(parts: Sequence[tuple[ExperimentConfig, list[int]]], n_joints: int) -> list[PlannedRun]:
    """One seeded run per robot × controller of every (config, robot indices) part; the robots
    of all parts share one model structure. Runs whose configs share a reference, control period
    and rate filter share one :class:`TrackingController`, and their controllers one stacked
    law, so that they cost one vectorised call per tick. The runs come ordered by that law's
    members (each member's rows consecutive, which keeps the stack cheap), each with whose it is."""
    groups: dict[tuple, list[tuple[int, ExperimentConfig, int, int]]] = {}  # key -> (part, config, r, c)
    for p, (config, robot_indices) in enumerate(parts):
        for d in config.disturbances:
            if d.joint > n_joints:
                raise ValueError(f"disturbances: joint {d.joint} does not exist on a {n_joints}-joint robot")
        group = groups.setdefault(_tracking_key(config), [])
        group += [(p, config, r, c) for r in robot_indices for c in range(len(config.controllers))]
    told: set[str] = set()
    out = []
    for planned in groups.values():
        rows = [controller_row(config, config.controllers[c], n_joints) for _, config, _, c in planned]
        law, order = stacked_law(rows, n_joints, told)
        config = planned[0][1]
        controller = TrackingController(
            law,
            reference(config.reference, n_joints),
            config.sim.control_period,
            sensing(config).rate,
        )
        for p, config, r, c in (planned[i] for i in order):
            sensor_seed, disturbance_seed = np.random.SeedSequence([config.seed, r, c]).spawn(2)
            noise = sensing(config).noise_std
            encoder = Encoder(config.sensor.encoder_counts_per_rev, noise, np.random.default_rng(sensor_seed))
            events = tuple(config.disturbances), tuple(config.payload_changes)
            gains, model = observer_gains(config), controller_model(config, config.controllers[c], r, n_joints)
            rng = np.random.default_rng(disturbance_seed)
            run = Run(controller, encoder, rng, *events, observer_gains=gains, control_model=model)
            out.append(PlannedRun(run, p, r, c))
    return out
