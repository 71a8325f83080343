"""The calibration's protocol step (mrrsim.tune.protocol.run_protocol) on a planted plant: what it
writes into the comparison's shared tuning block is the search space's mapping of the best
candidate (a listed value, a rounded whole number, a coupled key), not the optimiser's raw numbers."""

from __future__ import annotations

import types

import yaml

from mrrsim.config.calibrate import Protocol
from mrrsim.sweep.run import executor_for
from mrrsim.tune.engine import Evaluations
from mrrsim.tune.plants import Plant
from mrrsim.tune.protocol import run_protocol

BASE = {
    "name": "planted",
    "robots": ["parallel"],
    "sim": {"duration": 0.3},
    "reference": {"kind": "sine", "amplitude_deg": 20.0, "frequency_hz": 0.5},
    "tuning": {"kp": 150.0, "kd": 15.0, "m": 0.45, "n": 0.55, "fuzzy_gain": 10.0, "e_range_deg": 2.0, "e_dot_range_deg_s": 10.0},
    "controllers": [{"name": "PD", "type": "pd"}, {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}],
}
LISTED = (0.3, 0.45, 0.6)


def test_the_protocol_writes_a_listed_an_integer_and_a_coupled_parameter_as_its_space_maps_them(tmp_path):
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(BASE))
    protocol = Protocol(
        plants=1, experiment="base.yaml", tuned="IT2 fixed", budget=4, effort={"ratio": 100.0},
        sampler={"kind": "random", "seed": 2, "population": 3},
        space=[
            {"key": "tuning.m", "values": list(LISTED)},
            {"key": "tuning.fuzzy_gain", "low": 5, "high": 15, "integer": True},
            {"key": "tuning.n", "low": 0.4, "high": 0.6, "coupled": [{"key": "tuning.kd", "factor": 30.0}]},
        ],
    )  # fmt: skip
    config = types.SimpleNamespace(protocol=protocol, name="planted", plugins=[], batch_points=100)
    plant = Plant("v", "localise", 0, {}, {}, {}, {"PD": 1.0}, True)
    with executor_for(None, None, tmp_path / "scratch") as (executor, slots, threads):
        evaluations = Evaluations(tmp_path, 100, executor, slots, threads)
        outcome = run_protocol(config, tmp_path, tmp_path, [plant], evaluations, progress=False)
    (result,) = outcome.results
    tuned = result.tuned
    assert set(tuned) == {"tuning.m", "tuning.fuzzy_gain", "tuning.n", "tuning.kd"}  # the coupled key too
    assert tuned["tuning.m"] in LISTED  # the value, not its index 0 or 1
    assert isinstance(tuned["tuning.fuzzy_gain"], int) and 5 <= tuned["tuning.fuzzy_gain"] <= 15
    assert tuned["tuning.kd"] == 30.0 * tuned["tuning.n"]
    assert result.mse is not None and set(result.mse["parallel"]) == {"PD", "IT2 fixed"}
