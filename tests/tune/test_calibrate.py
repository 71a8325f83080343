"""mrrsim calibrate and the tuning space it needs: the target objective and the tolerance on hand
numbers, experiment and coupled keys reaching the experiment, the set's geometry (box, touching
sides, regions, spread) on hand-made points, the orderings on hand-made tables, and a calibration
on real MuJoCo runs that must recover a plant planted in the test and exclude one with twice its
joint-1 friction."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from mrrsim.cli import main
from mrrsim.config import ConfigError, ExperimentConfig, load_experiment, validate
from mrrsim.config.tune import Objective, Parameter
from mrrsim.experiment import run_suite
from mrrsim.resources import configs_dir
from mrrsim.tune.calibrate import inside, localised_box, regions, run_calibrate, spread, touching
from mrrsim.tune.plants import Plant, accepted, ratios_of
from mrrsim.tune.calibration_report import ORDERINGS, ordering_shares
from mrrsim.tune.protocol import PlantResult
from mrrsim.tune.engine import Setup
from mrrsim.tune.run import load_tune
from mrrsim.tune.score import effort_limits, run_value, score

BASE = {
    "name": "planted",
    "robots": ["parallel"],
    "sim": {"duration": 4.0},
    "sensor": {"rate": {"kind": "difference"}},
    "reference": {"kind": "sine", "amplitude_deg": 30.0, "frequency_hz": 0.25},
    "tuning": {"kp": 150.0, "kd": 15.0, "fuzzy_gain": 10.0, "e_range_deg": 2.0, "e_dot_range_deg_s": 10.0},
    "controllers": [{"name": "PD", "type": "pd"}],
}


def _record(mse: dict[str, list[float]], status: str = "done") -> dict:
    return {"status": status, "runs": [{"robot": r, "controller": "PD", "mse_deg2": v} for r, v in mse.items()]}


def test_the_target_objective_is_the_largest_or_summed_log_ratio_on_hand_numbers():
    """Ours 1.0, 0.5, 2.0, 0.25 against 2.0, 0.5, 1.0, 1.0: |log| = ln 2, 0, ln 2, ln 4."""
    targets = [
        {"robot": "parallel", "joint": 1, "value": 2.0},
        {"robot": "parallel", "joint": 2, "value": 0.5},
        {"robot": "perpendicular", "joint": 1, "value": 1.0},
        {"robot": "perpendicular", "joint": 2, "value": 1.0},
    ]
    record = _record({"parallel": [1.0, 0.5], "perpendicular": [2.0, 0.25]})
    worst = Objective(metric="mse_deg2", reduce="max", targets=targets)
    assert run_value(record, worst) == pytest.approx(math.log(4.0), rel=1e-12)
    total = Objective(metric="mse_deg2", reduce="sum", targets=targets)
    assert run_value(record, total) == pytest.approx(2 * math.log(2.0) + math.log(4.0), rel=1e-12)
    smooth = Objective(metric="mse_deg2", reduce="rms", targets=targets)  # √((ln²2 + 0 + ln²2 + 4 ln²2) / 4)
    assert run_value(record, smooth) == pytest.approx(math.log(2.0) * math.sqrt(1.5), rel=1e-12)
    # no effort rule: the told value is the objective itself, and the candidate is feasible
    result = score([record], [effort_limits(None, None)], worst)
    assert result.feasible and result.value == pytest.approx(math.log(4.0))
    with pytest.raises(ValueError, match="no run of robot 'other'"):
        run_value(record, Objective(targets=[{"robot": "other", "joint": 1, "value": 1.0}]))


def test_the_tolerance_is_relative_on_every_target_as_stated():
    """±5 % on ours / target, not on its log: 0.951 is in (|log| 0.0502 > log 1.05 = 0.0488), 1.0501 is out."""
    assert accepted({"a": 1.05, "b": 0.95}, 0.05)
    assert accepted({"a": 0.951, "b": 1.0}, 0.05) and abs(math.log(0.951)) > math.log(1.05)
    assert not accepted({"a": 1.0501, "b": 1.0}, 0.05)
    assert not accepted({"a": 1.0, "b": 0.9499}, 0.05)
    assert not accepted(None, 0.05)  # a failed run is never accepted
    config_records = [_record({"parallel": [2.1, 0.5]}), _record({"parallel": [1.9, 0.5]})]

    class _Config:
        objective = Objective(targets=[{"robot": "parallel", "joint": 1, "value": 2.0}])

    # the ratio is the geometric mean over the training runs: sqrt(2.1 · 1.9) / 2
    assert ratios_of(config_records, _Config)["parallel j1"] == pytest.approx(math.sqrt(2.1 * 1.9) / 2.0, rel=1e-12)
    assert ratios_of([_record({"parallel": [1.0, 1.0]}, status="failed")], _Config) is None


def _tune_file(directory: Path, space: list[dict], base: dict = BASE) -> Path:
    (directory / "base.yaml").write_text(yaml.safe_dump(base))
    path = directory / "tune.yaml"
    tune = {"name": "t", "base": "base.yaml", "controllers": [{"name": "PD", "space": space}], "budget": 4,
            "sampler": {"kind": "random", "population": 3},
            "objective": {"targets": [{"robot": "parallel", "joint": 1, "value": 1.0}]}, "effort": None}
    path.write_text(yaml.safe_dump(tune))
    return path


def test_experiment_keys_whole_numbers_lists_and_coupled_keys_reach_the_experiment(tmp_path):
    """Kd coupled to Kp as 2.6·Kp·T (the per-sample reading): at Kp = 1000 and T = 5 ms, Kd = 13
    N·m·s/rad; with T left to the base (10 ms), Kd = 26. The friction reaches the built robot, the
    delay is a whole number of ticks."""
    space = [
        {"key": "robots.*.joints.joint1.friction", "scope": "experiment", "low": 1, "high": 50, "scale": "log"},
        {"key": "sim.delay_ticks", "scope": "experiment", "low": 0, "high": 2, "integer": True},
        {"key": "sim.control_period", "scope": "experiment", "values": [0.01, 0.005]},
        {"key": "tuning.kp", "low": 30, "high": 3000, "scale": "log",
         "coupled": [{"key": "tuning.kd", "factor": 2.6, "per": "sim.control_period"}]},
    ]
    path = _tune_file(tmp_path, space)
    setup = Setup(load_tune(path), tmp_path)
    (resolved,) = setup.spaces
    # the base's period (searched as its index in the list) and delay; the middle of the friction's log bounds
    assert resolved.start["sim.control_period"] == 0 and resolved.start["sim.delay_ticks"] == 0
    assert resolved.start["robots.*.joints.joint1.friction"] == pytest.approx(math.sqrt(50.0))
    params = {"robots.*.joints.joint1.friction": 7.5, "sim.delay_ticks": 2, "sim.control_period": 1, "tuning.kp": 1000.0}
    entry, world = resolved.candidate(params), resolved.world(params)
    assert entry["tuning"]["kp"] == 1000.0 and entry["tuning"]["kd"] == pytest.approx(13.0, rel=1e-12)
    config = setup.training_point(entry, *setup.training[0], 0, world=world).config
    assert config.sim.delay_ticks == 2 and isinstance(config.sim.delay_ticks, int) and config.sim.control_period == 0.005
    joint1 = next(m for m in config.robots[0].modules if m.name == "joint1")
    assert joint1.params.friction == 7.5
    del params["sim.control_period"]
    space[2] = {"key": "sim.physics_dt", "scope": "experiment", "values": [0.001, 0.0005]}
    (resolved,) = Setup(load_tune(_tune_file(tmp_path, space)), tmp_path).spaces
    assert resolved.candidate({**params, "sim.physics_dt": 0})["tuning"]["kd"] == pytest.approx(26.0, rel=1e-12)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"key": "tuning.kp", "low": 30, "high": 1.0e308, "scale": "log"}, r"tuning.kp: bound 1e\+308 cannot be searched"),
        ({"key": "tuning.kp", "low": -1.0e200, "high": 300}, r"tuning.kp: bound -1e\+200 cannot be searched"),
        ({"key": "sim.delay_ticks", "scope": "experiment", "low": 0, "high": 2.5, "integer": True}, "whole numbers"),
        ({"key": "tuning.kp", "values": [100, 200], "low": 1}, "give values, or low and high"),
        ({"key": "tuning", "scope": "experiment", "low": 1, "high": 2}, "sets the world, not the controllers"),
        ({"key": "sim.control_period", "scope": "experiment", "values": [0.02, 0.005]}, r"start 0.01 is not one of"),
    ],
)
def test_a_bad_space_is_one_clear_error_naming_the_key(tmp_path, capsys, change, message):
    """Through the command line: exit 2 and one line, not a traceback (a 1.0e+308 bound on a log
    scale once ended in matplotlib's OverflowError)."""
    path = _tune_file(tmp_path, [change])
    assert main(["tune", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert __import__("re").search(message, err), err


def test_the_box_the_touched_sides_the_widening_and_the_regions_on_hand_numbers():
    space = [Parameter(key="a", low=1.0, high=100.0, scale="log"), Parameter(key="b", low=0.0, high=10.0),
             Parameter(key="c", values=[0.01, 0.02])]
    near = [{"a": 4.0, "b": 2.0, "c": 0.01}, {"a": 16.0, "b": 4.0, "c": 0.02}]
    box = localised_box(space, near, margin=0.25)
    # a: ln 4 … ln 16, width ln 4, each side out by ln 4 / 4 → 4 / √2 … 16·√2; b: 2 … 4 → 1.5 … 4.5; c whole
    assert box[0].low == pytest.approx(4 / math.sqrt(2)) and box[0].high == pytest.approx(16 * math.sqrt(2))
    assert (box[1].low, box[1].high) == pytest.approx((1.5, 4.5)) and box[2] == space[2]
    assert box[0].start == pytest.approx(8.0)  # the geometric middle, where a study of the box starts
    plant = lambda a, b: Plant("v", "box 1", 0, {"a": a, "b": b, "c": 0}, {}, {}, {}, True)  # noqa: E731
    inner, outer = touching(box, space, [plant(4 / math.sqrt(2) * 1.01, 3.0), plant(10.0, 3.0)])
    assert inner == ["a low"] and outer == []
    # the next round's box: the accepted plants' hull, out by a quarter of its width, cut at the bound 1
    nxt = localised_box(space, [{"a": 2.0, "b": 3.0}, {"a": 32.0, "b": 5.0}], margin=0.25)
    assert (nxt[0].low, nxt[0].high) == pytest.approx((1.0, 64.0)) and (nxt[1].low, nxt[1].high) == pytest.approx((2.5, 5.5))
    assert inside({"a": 3.0, "b": 3.0, "c": 0}, nxt) and not inside({"a": 70.0, "b": 3.0, "c": 0}, nxt)
    at_bound = [Parameter(key="a", low=1.0, high=100.0, scale="log")]
    assert touching(at_bound, at_bound, [plant(1.0, 3.0)]) == ([], ["a low"])
    # two clusters far apart in the box's unit square: two regions; 64 samples in 2-D: link below 2/8
    far = [plant(5.0, 2.0), plant(5.2, 2.1), plant(20.0, 4.2), plant(21.0, 4.3)]
    labels = regions(far, box[:2], sampled=64)
    assert labels[0] == labels[1] != labels[2] == labels[3]
    assert len(set(regions(far[:2], box[:2], sampled=64))) == 1


def test_the_spread_starts_at_the_centre_and_goes_to_the_farthest_plants():
    """On a line of five plants (Kp 1 … 16, log spaced): the centre is the middle one, then the two ends."""
    plants = [Plant("v", "box 1", i, {}, {"sim.delay_ticks": 0}, {"kp": 2.0**i}, {}, True) for i in range(5)]
    centre, chosen = spread(plants, 3)
    assert centre.number == 2 and [p.number for p in chosen] == [2, 0, 4]
    assert spread([], 3) == (None, [])


def test_the_orderings_count_the_plants_where_each_holds_on_every_cell():
    def result(it2: float, t1: float) -> PlantResult:
        mse = {"PD": [2.0, 2.0], "T1 fixed": [t1, t1], "T1 varying": [t1 * 0.9, t1 * 0.9],
               "IT2 fixed": [it2, 1.5], "IT2 varying": [it2 * 0.9, 1.4]}
        return PlantResult(None, "p", {}, {"parallel": mse})

    results = [result(1.0, 1.2), result(1.3, 1.2)]  # IT2 fixed beats T1 fixed on j1 of the first plant only
    every, per_cell = ordering_shares(results, ORDERINGS["IT2 fixed < T1 fixed"])
    assert every == 0.0 and per_cell == [0.5, 0.0]  # j2: IT2 fixed 1.5 against T1 fixed 1.2 on both
    every, per_cell = ordering_shares(results, ORDERINGS["every fuzzy controller < PD"])
    assert every == 1.0 and per_cell == [1.0, 1.0]
    assert results[0].pim("parallel", "IT2 fixed", "PD") == pytest.approx([50.0, 25.0])


def _planted_mse(friction: tuple[float, float]) -> list[float]:
    """The oracle: PD on the planted plant through mrrsim run's own path."""
    data = copy.deepcopy(BASE)
    joints = {"joint1": {"friction": friction[0]}, "joint2": {"friction": friction[1]}}
    data["robots"] = [{**_standard("parallel"), "name": "parallel", "joints": joints}]
    (result,) = run_suite(validate(data, ExperimentConfig, "planted plant"), progress=False)
    assert result.failure is None
    return [float(v) for v in result.metrics.mse_deg2]


def _standard(name: str) -> dict:
    from mrrsim.config import standard_robot

    return {k: v for k, v in standard_robot(name).model_dump(mode="json").items() if k != "name"}


def test_a_calibration_recovers_a_planted_plant_and_excludes_one_with_twice_its_joint_1_friction(tmp_path):
    """A plant with 10 and 4 N·m of Coulomb friction is simulated; its two PD MSEs are the targets.
    The calibration over both frictions (log boxes a decade wide) must accept a set that surrounds
    the planted plant, and not a plant with 20 N·m on joint 1, whose joint-1 MSE differs by far more
    than the 5 % tolerance."""
    planted, twice = (10.0, 4.0), (20.0, 4.0)
    targets = _planted_mse(planted)
    other = _planted_mse(twice)
    assert abs(other[0] / targets[0] - 1.0) > 0.05  # the second plant is distinguishable at all
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(BASE))
    space = [
        {"key": "robots.*.joints.joint1.friction", "scope": "experiment", "low": 2, "high": 50, "scale": "log"},
        {"key": "robots.*.joints.joint2.friction", "scope": "experiment", "low": 1, "high": 20, "scale": "log"},
    ]
    config = {
        "name": "planted",
        "base": "base.yaml",
        "controllers": [{"name": "PD", "label": "frictions", "space": space}],
        "objective": {"reduce": "max", "targets": [
            {"robot": "parallel", "joint": j + 1, "value": v} for j, v in enumerate(targets)]},
        "tolerance": 0.05,
        "budget": 31,
        "sampler": {"kind": "cmaes", "seed": 0, "population": 6},
        "sample": {"points": 32, "rounds": 2},
    }
    path = tmp_path / "calibrate.yaml"
    path.write_text(yaml.safe_dump(config))
    outcome = run_calibrate(path, out=tmp_path / "out", progress=False)
    good = [p for p in outcome.plants if p.accepted]
    f1 = [p.world["robots.*.joints.joint1.friction"] for p in good]
    f2 = [p.world["robots.*.joints.joint2.friction"] for p in good]
    assert len([p for p in good if p.phase.startswith("box")]) >= 3
    assert min(f1) <= planted[0] <= max(f1) and min(f2) <= planted[1] <= max(f2)
    assert max(f1) < 15.0  # nothing near the second plant's 20 N·m
    # the second plant, put through the same ratios, is refused by the tolerance
    ratios = {"parallel j1": other[0] / targets[0], "parallel j2": other[1] / targets[1]}
    assert not accepted(ratios, 0.05)
    (m,) = outcome.maps
    assert m.regions == 1 and not m.touches_bound
    text = (outcome.directory / "calibration.md").read_text()
    assert "| frictions |" in text and (outcome.directory / "set_frictions.png").stat().st_size > 10_000
    # the centre, shipped as a robot file and an experiment on it, carries its frictions to the model
    centre = load_experiment(outcome.directory / "centre" / "paper_planted.yaml")
    joint1 = next(m for m in centre.robots[0].modules if m.name == "joint1")
    assert joint1.params.friction == outcome.centre.world["robots.*.joints.joint1.friction"]
    # resumed: nothing is simulated again
    assert run_calibrate(path, out=tmp_path / "out", progress=False).evaluated == 0


def test_a_calibration_config_needs_targets_and_one_controller(tmp_path):
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(BASE))
    config = {"name": "c", "base": "base.yaml", "budget": 4,
              "controllers": [{"name": "PD", "space": [{"key": "tuning.kp", "low": 30, "high": 300}]}]}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(ConfigError, match="objective.targets: a calibration needs the printed values"):
        run_calibrate(path, out=tmp_path / "out", progress=False)
    config["objective"] = {"targets": [{"robot": "parallel", "joint": 1, "value": 1.0}]}
    config["controllers"].append({"name": "IT2 fixed", "space": [{"key": "tuning.m", "low": 0.1, "high": 1}]})
    path.write_text(yaml.safe_dump(config))
    with pytest.raises(ConfigError, match="a calibration tunes variants of one controller"):
        run_calibrate(path, out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()


def test_a_shipped_calibration_s_header_states_its_own_tolerance():
    """The header's "within ±N %" is the file's tolerance (it once said 5 % over tolerance: 0.10)."""
    import re

    for path in sorted((configs_dir() / "calibrate").glob("*.yaml")):
        data = yaml.safe_load(path.read_text())
        if "tolerance" not in data:
            continue
        header = "".join(line for line in path.read_text().splitlines(keepends=True)[:5] if line.startswith("#"))
        stated = [float(v) for v in re.findall(r"within ±?(\d+(?:\.\d+)?) %", header)]
        assert stated and all(v / 100 == data["tolerance"] for v in stated), (path.name, stated, data["tolerance"])


@pytest.mark.parametrize(
    "protocol, message",
    [
        ({"tuned": "IT2 fixd"}, "IT2 fixd"),
        ({"space": [{"key": "tuning.mm", "low": 0.3, "high": 0.6}]}, "tuning.mm"),
    ],
)
def test_a_bad_protocol_fails_before_the_first_evaluation(tmp_path, capsys, protocol, message):
    """The protocol's tuning is built on its experiment at the start (and by validate): a typo in it
    used to fail only after the localise and map phases had run."""
    base = {**BASE, "controllers": [{"name": "PD", "type": "pd"}, {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}]}
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    config = {"name": "c", "base": "base.yaml", "budget": 4,
              "controllers": [{"name": "PD", "space": [{"key": "tuning.kp", "low": 30, "high": 300}]}],
              "objective": {"targets": [{"robot": "parallel", "joint": 1, "value": 1.0}]},
              "protocol": {"plants": 1, "experiment": "base.yaml", "tuned": "IT2 fixed", "budget": 2,
                           "space": [{"key": "tuning.m", "low": 0.3, "high": 0.6}], **protocol}}  # fmt: skip
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["validate", str(path)]) == 2
    assert message in capsys.readouterr().err
    with pytest.raises(ConfigError, match=message):
        run_calibrate(path, out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()
