"""Each cell beside the thesis's (mrrsim.analysis.beside_thesis, the tables' layout of it): the
predicted ranges against the committed protocol table read here by hand, the claims against the
thesis's own table and hand-made orderings."""

from __future__ import annotations

import csv
import dataclasses

import numpy as np

from mrrsim.analysis import Metrics
from mrrsim.analysis.beside_thesis import cells, claims, plants_in_range, predicted_ranges, thesis_claims
from mrrsim.analysis.tables import all_tables
from mrrsim.config import load_experiment
from mrrsim.experiment.report import results_document
from mrrsim.experiment.suite import RunResult
from mrrsim.resources import configs_dir

CENTRE = "per-sample-box-2-46"  # the shipped plant (configs/calibrate/thesis_plant/README.md)


def _column(robot: str, controller: str, joint: str) -> list[float]:
    with (configs_dir() / "calibrate" / "thesis_plant" / "protocol_results.csv").open(newline="") as f:
        return [
            float(r["mse_deg2"])
            for r in csv.DictReader(f)
            if (r["robot"], r["controller"], r["joint"]) == (robot, controller, joint) and r["plant"] != CENTRE
        ]


def test_the_predicted_range_is_the_min_and_max_over_the_23_other_plants():
    ranges = predicted_ranges()
    assert plants_in_range() == 23
    for robot, controller, joint in [("parallel", "PD", "1"), ("perpendicular", "IT2 varying", "2"), ("parallel", "T1 fixed", "2")]:
        values = _column(robot, controller, joint)
        assert len(values) == 23
        assert ranges[robot][controller][int(joint) - 1] == (min(values), max(values))
    assert ranges["parallel"]["PD"][0] == (1.13405, 1.29812)  # as the file prints them


def test_every_claim_holds_on_every_cell_of_the_thesis_s_own_tables():
    marks = thesis_claims()
    assert len(marks) == 5 and all(len(row) == 4 for row in marks.values())
    assert all(v is True for row in marks.values() for v in row.values())


def test_claims_mark_each_cell_and_a_missing_controller():
    one = {"PD": 1.0, "T1 fixed": 0.5, "T1 varying": 0.4, "IT2 fixed": 0.6, "IT2 varying": 0.3}
    mse = {("r", name): [v, 2 * v] for name, v in one.items()}
    mse[("r", "IT2 varying")] = [0.3, 0.9]  # joint 2: worse than T1 varying (0.8), not best, still < IT2 fixed 1.2
    marks = claims(mse, ["r"])
    assert marks["every fuzzy controller beats PD"] == {"r j1": True, "r j2": True}
    assert marks["IT2 fixed beats T1 fixed"] == {"r j1": False, "r j2": False}
    assert marks["IT2 varying beats T1 varying"] == {"r j1": True, "r j2": False}
    assert marks["IT2 varying is the best of the five"] == {"r j1": True, "r j2": False}
    assert marks["varying beats fixed (T1 and IT2)"] == {"r j1": True, "r j2": True}
    del mse[("r", "T1 fixed")]
    assert claims(mse, ["r"])["IT2 fixed beats T1 fixed"] == {"r j1": None, "r j2": None}


@dataclasses.dataclass
class _Metrics:
    mse_deg2: np.ndarray
    rms_torque: np.ndarray
    peak_torque: np.ndarray
    saturated: bool = False
    saturation: tuple = (0.0, 0.0)


@dataclasses.dataclass
class _Result:
    robot: str
    controller: str
    metrics: _Metrics | None
    failure: str | None = None


def test_the_table_puts_each_cell_beside_the_thesis_s():
    """parallel's PD at 1.1432, 0.3091 deg² and IT2 fixed at 0.7505, 0.2136 (the main job's): ratios
    by hand 1.1432 / 1.2478 = 0.916 and 0.2136 / 0.1851 = 1.154; PIm (1.1432 − 0.7505) / 1.1432 = 34.35 %."""
    results = [
        _Result("parallel", "PD", _Metrics(np.array([1.1432, 0.3091]), np.ones(2), np.ones(2))),
        _Result("parallel", "IT2 fixed", _Metrics(np.array([0.7505, 0.2136]), np.ones(2), np.ones(2))),
        _Result("parallel", "T1 fixed", None, "diverged"),
    ]
    table = all_tables(results, "PD", "t ∈ [0, 60) s", frozenset({"parallel"}))
    assert "**parallel**, the thesis's robot (Table 4.3): MSE over t ∈ [0, 60) s; PIm against PD." in table
    assert "| PD | 1 | 1.2478 (–) | 1.1432 (–) | 0.916 | 1.1341–1.2981 | yes |" in table
    assert "| IT2 fixed | 1 | 0.6098 (51.13) | 0.7505 (34.35) | 1.231 | 0.4875–1.2541 | yes |" in table
    assert "| IT2 fixed | 2 | 0.1851 (44.29) | 0.2136 (30.90) | 1.154 | 0.1564–0.3340 | yes |" in table
    assert "| T1 fixed | 1 |" not in table  # a failed run has no cell
    assert "| IT2 fixed beats T1 fixed | – | – |" in table  # T1 fixed did not finish
    assert [c.controller for c in cells({("parallel", "PD"): [3.0, 3.0]}, "parallel")] == ["PD", "PD"]
    outside = cells({("parallel", "PD"): [3.0, 0.3]}, "parallel")
    assert [c.inside for c in outside] == [False, True]
    assert "Beside Table" not in all_tables(results, "PD", "t ∈ [0, 60) s")


def test_results_json_carries_each_cell_s_ratio_and_the_claims_only_for_the_thesis_s_run():
    """results.json of the main job's config: the thesis's MSE, ours ÷ it, the range and inside per
    joint, and the claims; a hand-tuned run (another world) has neither."""
    def run(robot, controller, mse):
        two = np.ones(2)
        return RunResult(robot, controller, None, Metrics(np.array(mse), two, two, two, 10), None, None)

    results = [run("parallel", "PD", [1.1432, 0.3091]), run("parallel", "IT2 fixed", [0.7505, 0.3])]
    document = results_document(load_experiment(configs_dir() / "paper.yaml"), results, provenance_record={})
    pd, it2 = document["runs"]
    assert pd["thesis"]["thesis_mse_deg2"] == [1.2478, 0.3323]
    assert pd["thesis"]["ratio"] == [1.1432 / 1.2478, 0.3091 / 0.3323]
    assert pd["thesis"]["predicted_mse_deg2"][0] == [1.13405, 1.29812] and pd["thesis"]["inside"] == [True, True]
    assert it2["thesis"]["inside"] == [True, True] and it2["thesis"]["ratio"][1] == 0.3 / 0.1851
    assert document["claims"]["IT2 fixed beats T1 fixed"] == {"parallel j1": None, "parallel j2": None}
    handtuned = results_document(load_experiment(configs_dir() / "paper_handtuned.yaml"), results, provenance_record={})
    assert "claims" not in handtuned and all("thesis" not in r for r in handtuned["runs"])
