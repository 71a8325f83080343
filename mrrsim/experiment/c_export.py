"""One controller of an experiment config, for one of its robots, exported as a C99 library
(:mod:`mrrsim.control.export_c`): the controller the loop would run for that robot, reset for one
run, with the robot's torque limits for the saturation."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

import mrrsim
from mrrsim.config import ExperimentConfig
from mrrsim.control import TrackingController
from mrrsim.control.export_c import ExportError, c_sources
from mrrsim.control.model_terms import needs_of
from mrrsim.control.rate import RATE_ESTIMATORS
from mrrsim.experiment.build import control_law, reference, robot_model, sensing
from mrrsim.experiment.suite import robot_labels
from mrrsim.robot import RobotReadout


def _readout(config: ExperimentConfig, robot: str) -> RobotReadout:
    labels = robot_labels(config)
    if robot not in labels:
        raise ExportError(f"no robot {robot!r}; the config has {labels}")
    return RobotReadout.from_model(robot_model(config.robots[labels.index(robot)]))


def robot_joints(config: ExperimentConfig, robot: str) -> list[str]:
    """The labels of ``robot``'s controlled joints, in control order (a recording's columns)."""
    return [j.module for j in _readout(config, robot).joints]


def exported_controller(config: ExperimentConfig, name: str, robot: str) -> tuple[TrackingController, np.ndarray]:
    """The controller ``name`` of ``config`` as the loop runs it on ``robot``, reset for one run, and
    the robot's torque limits (N·m per joint)."""
    cfg = next((c for c in config.controllers if c.name == name), None)
    if cfg is None:
        raise ExportError(f"no controller {name!r}; the config has {[c.name for c in config.controllers]}")
    if needs_of(cfg):
        raise ExportError(
            f"controller {name!r} ({cfg.type}) needs the robot's model ({', '.join(sorted(needs_of(cfg)))}), which "
            "the C export does not carry; export a model-free controller"
        )
    if RATE_ESTIMATORS.resolve(config.sensor.rate.kind).model_based:
        raise ExportError(
            f"sensor.rate {config.sensor.rate.kind!r} is the simulator's model-based observer, which the C "
            "controller cannot run; export with a filter (e.g. --set sensor.rate.kind=lowpass)"
        )
    readout = _readout(config, robot)
    n_joints = readout.n_joints
    controller = TrackingController(
        control_law(cfg, config, n_joints), reference(config.reference, n_joints), config.sim.control_period,
        sensing(config).rate,
    )  # fmt: skip
    controller.reset(np.zeros(n_joints))
    return controller, np.asarray(readout.torque_limit, dtype=float)


def export_c(
    config: ExperimentConfig, source: str, name: str, robot: str, out: Path, precision: str = "double"
) -> list[Path]:
    """Write ``controller.h``, ``controller.c``, ``harness.c`` and a Makefile for controller
    ``name`` on ``robot`` into ``out``; the header names the config (``source``), its hash and
    mrrsim's version."""
    controller, limits = exported_controller(config, name, robot)
    digest = hashlib.sha256(config.model_dump_json().encode()).hexdigest()[:16]
    comment = (
        f"mrrsim {mrrsim.__version__}: controller {name!r} on robot {robot!r} of {source} (config sha256 {digest}), "
        f"{precision} precision, control period {config.sim.control_period} s"
    )
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for file, text in c_sources(controller, limits, comment, precision).items():
        (out / file).write_text(text)
        files.append(out / file)
    return files
