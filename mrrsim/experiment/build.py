"""From an :class:`~mrrsim.config.experiment.ExperimentConfig` to robots, controllers and runs."""

from __future__ import annotations

import importlib
import json
import math
from typing import Sequence

import numpy as np

from mrrsim.config import standard_robot
from mrrsim.config.experiment import (
    Controller,
    CustomController,
    ExperimentConfig,
    FixedFuzzyController,
    MultiSineReference,
    PDController,
    PerJoint,
    PointToPointReference,
    Reference,
    SineReference,
    VaryingFuzzyController,
)
from mrrsim.control import (
    PD,
    ControlLaw,
    FixedFuzzy,
    FuzzyPDGroup,
    MultiSine,
    PointToPoint,
    TrackingController,
    VaryingFuzzy,
    sine,
)
from mrrsim.control import Reference as ReferenceTrajectory
from mrrsim.robot import RobotDescription
from mrrsim.sim import Disturbance, Encoder, LoopSettings, PayloadChange, Run


def per_joint(value: PerJoint, n_joints: int, key: str) -> np.ndarray:
    """A config value given once for all joints or once per joint, as an (n_joints,) array."""
    array = (
        np.broadcast_to(np.asarray(value, dtype=float), (n_joints,))
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if array.shape != (n_joints,):
        raise ValueError(f"{key} has {np.size(value)} values for a robot with {n_joints} joints")
    return array.copy()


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
    """The control law a controller entry names, with the shared tuning."""
    t = config.tuning
    if isinstance(cfg, CustomController):
        module, _, cls = cfg.path.partition(":")
        try:
            law = getattr(importlib.import_module(module), cls)(**cfg.params)
        except (ImportError, AttributeError) as err:
            raise ValueError(f"controller {cfg.name!r}: cannot load {cfg.path!r}: {err}") from None
        if not callable(law) or not hasattr(law, "reset"):
            raise ValueError(f"controller {cfg.name!r}: {cfg.path} is not a ControlLaw (needs reset() and __call__)")
        return law
    common = _shared_tuning(config, n_joints)
    if isinstance(cfg, PDController):
        return common["pd"]
    if isinstance(cfg, FixedFuzzyController):
        return FixedFuzzy(**common, sets=cfg.sets, engine=cfg.engine, **cfg.engine_params)
    assert isinstance(cfg, VaryingFuzzyController)
    return VaryingFuzzy(
        **common,
        sets=cfg.sets,
        f=np.asarray(t.adaptation_gain, dtype=float),
        lam=_lambda(cfg, n_joints),
        law=cfg.law,
        shared=cfg.shared_theta,
    )


def _shared_tuning(config: ExperimentConfig, n_joints: int) -> dict:
    """The tuning every PD/fuzzy controller of a suite shares (Sec. 4.4.1), as law arguments."""
    t = config.tuning
    return dict(
        pd=PD(per_joint(t.kp, n_joints, "tuning.kp"), per_joint(t.kd, n_joints, "tuning.kd")),
        e_scale=np.radians(per_joint(t.e_range_deg, n_joints, "tuning.e_range_deg")),
        e_dot_scale=np.radians(per_joint(t.e_dot_range_deg_s, n_joints, "tuning.e_dot_range_deg_s")),
        gain=per_joint(t.fuzzy_gain, n_joints, "tuning.fuzzy_gain"),
        m=t.m,
        n=t.n,
        fou=t.fou_half_width,
    )


def _lambda(cfg: VaryingFuzzyController, n_joints: int) -> np.ndarray:
    return per_joint(cfg.lambda_, n_joints, f"controllers[{cfg.name}].lambda")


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


def _in_group(cfg: Controller) -> bool:
    """Whether a controller is a row of the (4.7) family that FuzzyPDGroup evaluates together."""
    if isinstance(cfg, (PDController, VaryingFuzzyController)):
        return True
    return isinstance(cfg, FixedFuzzyController) and cfg.engine == "tsk5" and not cfg.engine_params


def _group_key(config: ExperimentConfig) -> str:
    """What the rows of one :class:`FuzzyPDGroup` share: the reference, the control period and
    rate filter of their TrackingController, the normalisation ranges, the FOU and F. Rows of
    configs with equal keys (the points of a sweep, say) go into one group."""
    t = config.tuning
    shared = [config.reference.model_dump(), config.sim.control_period, config.sensor.rate_filter_hz]
    shared += [t.e_range_deg, t.e_dot_range_deg_s, t.fou_half_width, t.adaptation_gain]
    return json.dumps(shared, sort_keys=True)


def _group_law(entries: list[tuple[Controller, ExperimentConfig]], n_joints: int) -> FuzzyPDGroup:
    """One law whose rows are the given PD / fixed-TSK5 / varying controllers, in order, each
    with its own config's Kp, Kd, K_u, m and n (the configs share :func:`_group_key`)."""
    common = _shared_tuning(entries[0][1], n_joints)
    del common["pd"], common["gain"], common["m"], common["n"]
    rows = []
    for cfg, config in entries:
        t = config.tuning
        tuned = (per_joint(t.kp, n_joints, "tuning.kp"), per_joint(t.kd, n_joints, "tuning.kd"), t.m, t.n)
        if isinstance(cfg, PDController):
            rows.append(("t1", np.zeros(n_joints), np.zeros(n_joints), "none", False, *tuned))
            continue
        gain = per_joint(t.fuzzy_gain, n_joints, "tuning.fuzzy_gain")
        if isinstance(cfg, FixedFuzzyController):
            rows.append((cfg.sets, gain, np.zeros(n_joints), "none", False, *tuned))
        else:
            rows.append((cfg.sets, gain, _lambda(cfg, n_joints), cfg.law, cfg.shared_theta, *tuned))
    sets, gains, lams, laws, shared, kp, kd, m, n = zip(*rows)
    return FuzzyPDGroup(
        **common,
        pd=PD(np.array(kp), np.array(kd)),
        sets=list(sets),
        gain=np.array(gains),
        m=np.array(m),
        n=np.array(n),
        f=np.asarray(entries[0][1].tuning.adaptation_gain, dtype=float),
        lam=np.array(lams),
        adaptation=list(laws),
        shared=list(shared),
    )


def runs(parts: Sequence[tuple[ExperimentConfig, list[int]]], n_joints: int) -> list[Run]:
    """One seeded run per robot × controller of every (config, robot indices) part, ordered part
    by part and robot by robot; the robots of all parts share one model structure. The PD,
    fixed-TSK5 and varying controllers of runs whose configs share :func:`_group_key` share one
    :class:`FuzzyPDGroup` controller, one row per run, so that they cost one vectorised call per
    tick; other controllers get a controller each."""
    planned = []  # (config, its group key, its disturbances, its payload changes, r_index, c_index) per run
    for config, robot_indices in parts:
        for d in config.disturbances:
            if d.joint > n_joints:
                raise ValueError(f"disturbances: joint {d.joint} does not exist on a {n_joints}-joint robot")
        disturbances = tuple(
            Disturbance(d.kind, d.joint - 1, d.magnitude, d.start, d.frequency_hz) for d in config.disturbances
        )
        changes = tuple(PayloadChange(c.time, c.mass) for c in config.payload_changes)
        common = (config, _group_key(config), disturbances, changes)
        planned += [(*common, r, c) for r in robot_indices for c in range(len(config.controllers))]
    families: dict[str, list[tuple[Controller, ExperimentConfig]]] = {}
    for config, key, _, _, _, c in planned:
        if _in_group(config.controllers[c]):
            families.setdefault(key, []).append((config.controllers[c], config))

    def tracking(config: ExperimentConfig, law: ControlLaw) -> TrackingController:
        period, cutoff = config.sim.control_period, config.sensor.rate_filter_hz
        return TrackingController(law, reference(config.reference, n_joints), period, cutoff)

    shared = {key: tracking(entries[0][1], _group_law(entries, n_joints)) for key, entries in families.items()}
    out = []
    for config, key, disturbances, changes, r_index, c_index in planned:
        cfg = config.controllers[c_index]
        sensor_seed, disturbance_seed = np.random.SeedSequence([config.seed, r_index, c_index]).spawn(2)
        controller = shared[key] if _in_group(cfg) else tracking(config, control_law(cfg, config, n_joints))
        encoder = Encoder(
            config.sensor.encoder_counts_per_rev,
            math.radians(config.sensor.noise_std_deg),
            np.random.default_rng(sensor_seed),
        )
        out.append(Run(controller, encoder, np.random.default_rng(disturbance_seed), disturbances, changes))
    return out
