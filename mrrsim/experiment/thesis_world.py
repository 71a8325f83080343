"""Whether a run's numbers compare with the thesis's Tables 4.3/4.4: the tables' thesis columns
are printed only for a robot that is the paper's own, run in the paper's world.

The world is ``configs/paper.yaml``'s reference (4.51), loop timing and duration (60 s), sensor,
window, disturbances (none) and payload changes (none); the robot is the standard ``parallel`` or
``perpendicular`` as shipped. A run that changes any of them (a 20 s run, encoder noise, another
payload) gets no thesis column, since the thesis printed no number for it. The controllers and
their tuning may differ: those are what the columns compare.
"""

from __future__ import annotations

import functools

from mrrsim.config import ExperimentConfig, load_experiment
from mrrsim.experiment.build import robot_description
from mrrsim.experiment.suite import robot_labels
from mrrsim.resources import configs_dir

WORLD = {"reference", "sim", "sensor", "window", "disturbances", "payload_changes"}
"""The sections that must equal the paper's (``sim`` less its ``threads``, which change no number)."""


@functools.cache
def _paper() -> ExperimentConfig:
    return load_experiment(configs_dir() / "paper.yaml")


def _world(config: ExperimentConfig) -> dict:
    return config.model_dump(mode="json", include=WORLD, exclude={"sim": {"threads"}})


def _plant(item) -> dict:
    """A robot's description less its name (a standard robot written out inline keeps its label)."""
    return robot_description(item).model_dump(mode="json", exclude={"name"})


def thesis_robots(config: ExperimentConfig) -> frozenset[str]:
    """The labels of the robots whose tables may carry the thesis's printed values."""
    paper = _paper()
    if _world(config) != _world(paper):
        return frozenset()
    own = dict(zip(robot_labels(paper), map(_plant, paper.robots)))
    return frozenset(
        label for label, item in zip(robot_labels(config), config.robots) if label in own and _plant(item) == own[label]
    )
