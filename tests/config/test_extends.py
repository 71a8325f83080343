"""An experiment that extends another: the other's document, each top-level key given replacing its
whole, each file's relative paths read against its own folder; a circle refused. And a tuning
condition's model_scale, which makes every model-based controller's model wrong and no other."""

from __future__ import annotations

import pytest
import yaml

from mrrsim.config import ConfigError, load_experiment
from mrrsim.config.tune import Condition
from mrrsim.resources import configs_dir
from mrrsim.tune.space import experiment_document


def test_an_experiment_extends_another_key_by_key(tmp_path):
    """configs/baselines.yaml is the main job with its own controllers: the same robots (read from
    configs/robots/, beside paper.yaml), loop, sensing, reference and tuning. A file in another
    folder that extends it and sets sim: gets only the sim: it gives (a key replaces the base's
    whole), its own robot path read against its own folder."""
    paper, baselines = (load_experiment(configs_dir() / name) for name in ("paper.yaml", "baselines.yaml"))
    for key in ("robots", "sim", "sensor", "reference", "tuning", "baseline", "seed"):
        assert getattr(baselines, key) == getattr(paper, key), key
    assert [c.name for c in baselines.controllers][:5] == [c.name for c in paper.controllers]
    assert len(baselines.controllers) == 12 and baselines.name == "baselines"
    (tmp_path / "robots").mkdir()
    robot = yaml.safe_load((configs_dir() / "robots" / "thesis_plant_parallel.yaml").read_text())
    (tmp_path / "robots" / "arm.yaml").write_text(yaml.safe_dump({**robot, "name": "arm"}))
    child = {"extends": str(configs_dir() / "baselines.yaml"), "sim": {"duration": 2.0}, "robots": ["robots/arm.yaml"]}
    (tmp_path / "child.yaml").write_text(yaml.safe_dump(child))
    config = load_experiment(tmp_path / "child.yaml")
    assert config.sim.duration == 2.0 and config.sim.control_period == 0.01  # the default, not paper's 5 ms
    assert [r.name for r in config.robots] == ["arm"] and len(config.controllers) == 12


def test_an_experiment_that_extends_itself_is_refused(tmp_path):
    (tmp_path / "a.yaml").write_text(yaml.safe_dump({"extends": "b.yaml", "name": "a"}))
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({"extends": "a.yaml", "name": "b"}))
    with pytest.raises(ConfigError, match=r"b\.yaml: extends: a\.yaml extends this file again"):
        load_experiment(tmp_path / "a.yaml")


def test_a_condition_s_model_scale_makes_the_model_based_controllers_models_wrong():
    """model_scale multiplies each model-based entry's own model.scale (friction 0.5 × 0.7 = 0.35)
    and gives one to an entry without; PD and the model-free sliding mode are left as they are."""
    entries = [
        {"name": "PD", "type": "pd"},
        {"name": "SMC", "type": "sliding_mode", "slope": 5.0, "switching_gain": 1.0, "boundary_layer_deg_s": 5.0},
        {"name": "PD+F", "type": "pd_friction", "model": {"scale": {"friction": 0.5}}},
        {"name": "CT", "type": "computed_torque", "bandwidth_hz": 3.0},
    ]
    condition = Condition(name="wrong", model_scale={"friction": 0.7, "mass": 1.2})
    document = experiment_document({"name": "x"}, condition, 1, entries, "PD")
    pd, smc, friction, ct = document["controllers"]
    assert pd == entries[0] and smc == entries[1]
    assert friction["model"]["scale"] == pytest.approx({"friction": 0.35, "mass": 1.2, "armature": 1.0, "damping": 1.0})
    assert ct["model"]["scale"] == pytest.approx({"friction": 0.7, "mass": 1.2, "armature": 1.0, "damping": 1.0})
    assert entries[2]["model"]["scale"] == {"friction": 0.5}  # the caller's entry is not changed
