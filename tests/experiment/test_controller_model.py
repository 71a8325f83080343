"""A model-based controller's model as a config names it: the plant's own by default (as the run
starts), a robot file relative to the config, factors on it; a robot of other joints refused."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mrrsim.config import load_experiment
from mrrsim.experiment.suite import plan
from mrrsim.resources import configs_dir

ROBOT = configs_dir() / "robots" / "thesis_plant_parallel.yaml"


def _config(tmp_path, model: dict | None, robots=("thesis_plant_parallel",)):
    data = yaml.safe_load((configs_dir() / "paper.yaml").read_text())
    entry = {"name": "PD+F", "type": "pd_friction", "gravity": True}
    if model is not None:
        entry["model"] = model
    data.update(robots=list(robots), controllers=[{"name": "PD", "type": "pd"}, entry])
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_experiment(path, ["sim.duration=0.1"])


def test_the_model_is_the_plant_s_by_default_and_a_file_scaled_when_named(tmp_path):
    """Default: the run's own plant (the thesis's parallel robot: friction 32.65 and 13.46 N·m). A
    robot file beside the config (the same robot with its friction set to 10 and 20 N·m), scaled by
    friction × 0.5 and mass × 1.5: the run's control_model holds 5 and 10 N·m and 1.5 × every body's
    mass, while the plant keeps its own; PD's run holds no model."""
    (batch,) = plan(_config(tmp_path, None))[1]
    pd_run, ff_run = batch.runs
    assert pd_run.control_model is None
    np.testing.assert_array_equal(ff_run.control_model.dof_frictionloss, [32.65, 13.46])
    robot = yaml.safe_load(ROBOT.read_text())
    robot["joints"]["joint1"]["friction"], robot["joints"]["joint2"]["friction"] = 10.0, 20.0
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "mine.yaml").write_text(yaml.safe_dump(robot))
    model = {"robot": "robots/mine.yaml", "scale": {"friction": 0.5, "mass": 1.5}}
    (batch,) = plan(_config(tmp_path, model))[1]
    held, plant = batch.runs[1].control_model, batch.models[1]
    np.testing.assert_allclose(held.dof_frictionloss, [5.0, 10.0])
    np.testing.assert_allclose(held.body_mass, 1.5 * plant.body_mass)
    np.testing.assert_array_equal(plant.dof_frictionloss, [32.65, 13.46])


def test_a_model_of_other_joints_is_refused_naming_the_controller(tmp_path):
    """A model robot whose controlled joints differ from the plant's is refused before anything
    runs, with the controller's key."""
    with pytest.raises(ValueError, match=r"controllers\[PD\+F\]\.model: its robot has 3 controlled joints, the plant 2"):
        plan(_config(tmp_path, {"robot": "three_joint"}))
