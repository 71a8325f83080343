"""The shipped thesis plant (configs/robots/thesis_plant_*.yaml, configs/paper.yaml's numbers) is
what `python scripts/rebuild_thesis_plant.py` rebuilds from the calibration's committed outputs."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from mrrsim.config import ConfigError, load_experiment
from mrrsim.tune.centre import rebuild, set_scalars, significant

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
STUDY = CONFIGS / "calibrate" / "thesis_plant"


@pytest.fixture(scope="module")
def rebuilt() -> dict[Path, str]:
    return rebuild(CONFIGS / "calibrate" / "thesis_plant.yaml", STUDY, CONFIGS / "paper.yaml")


def test_the_shipped_files_are_the_rebuild(rebuilt):
    """Both robot files and configs/paper.yaml, byte for byte (paper.yaml with its comments)."""
    assert sorted(p.relative_to(CONFIGS).as_posix() for p in rebuilt) == [
        "paper.yaml",
        "robots/thesis_plant_parallel.yaml",
        "robots/thesis_plant_perpendicular.yaml",
    ]
    for path, text in rebuilt.items():
        assert path.read_text() == text, f"{path} differs from the rebuild: run python scripts/rebuild_thesis_plant.py"


def test_the_rebuild_is_the_protocol_s_centre_rounded():
    """Against the committed tables read here by hand: the centre is the protocol's first plant
    (the run put its centre first), per-sample box 2 trial 46, and every shipped number is that
    plant's accepted_plants.csv row (and its protocol-tuned m, n) to 4 significant digits."""
    with (STUDY / "protocol_results.csv").open(newline="") as f:
        first = next(csv.DictReader(f))
    assert first["plant"] == "per-sample-box-2-46"
    with (STUDY / "accepted_plants.csv").open(newline="") as f:
        row = next(r for r in csv.DictReader(f) if (r["variant"], r["phase"], r["trial"]) == ("per-sample", "box 2", "46"))
    tuned = dict(item.split("=") for item in first["tuned"].split(";"))
    config = load_experiment(CONFIGS / "paper.yaml")
    assert config.sim.control_period == float(row["sim.control_period"]) == 0.005
    assert config.sim.delay_ticks == int(row["sim.delay_ticks"]) == 1
    for key, printed in [("kp", row["tuning.kp"]), ("kd", row["tuning.kd"]), ("m", tuned["tuning.m"]), ("n", tuned["tuning.n"])]:
        assert getattr(config.tuning, key) == float(f"{float(printed):.4g}"), key
    for robot in config.robots:
        joints = {m.name: m.params for m in robot.modules if m.module == "joint"}
        for joint in ("joint1", "joint2"):
            for key in ("friction", "damping", "armature"):
                value = float(row[f"robots.*.joints.{joint}.{key}"])
                assert getattr(joints[joint], key) == float(f"{value:.4g}"), (robot.name, joint, key)
    assert [r.name for r in config.robots] == ["parallel", "perpendicular"]
    assert config.tuning.kp == 1783.0 and config.tuning.kd == 23.18  # the README's 32.646… friction → 32.65, too


def test_significant_rounds_floats_and_keeps_ints():
    assert significant(1782.915592414134) == 1783.0 and significant(0.0014331702954614707) == 0.001433
    assert significant(1) == 1 and isinstance(significant(1), int) and significant(0.0) == 0.0


def test_set_scalars_keeps_comments_and_refuses_a_missing_key():
    text = "# a comment\nsim:\n  period: 0.01  # why\ntuning:\n  kp: 1.0\n"
    assert set_scalars(text, {"sim.period": 0.005, "tuning.kp": 2.5}, "x") == (
        "# a comment\nsim:\n  period: 0.005  # why\ntuning:\n  kp: 2.5\n"
    )
    with pytest.raises(ConfigError, match="tuning.kd"):
        set_scalars(text, {"tuning.kd": 1.0}, "x")
