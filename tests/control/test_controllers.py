"""The controller registry, per-controller settings and stacking, from config to closed loop.

Contract tests run over every registered controller type, in the manner of dm_control's
domains_test.py; toy_controller.py registers one from outside mrrsim, and the PID plugin of
examples/plugins is loaded here, so that the shipped example is held to the same contract (and the
registry is the same in every test worker, whichever tests it ran first).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest
import toy_controller  # noqa: F401 - registers the toy type, as a user's import would
import yaml

from mrrsim.config import ConfigError, load_experiment
from mrrsim.control import (
    CONTROLLERS,
    PD,
    ControllerRow,
    FuzzyPD,
    Stack,
    TrackingController,
    sine,
    validate_controller,
)
from mrrsim.control.schema import TuningConfig
from mrrsim.control.model_terms import needs_of
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import robot_model, runs
from mrrsim.fuzzy.macvicar_whelan import FOU_HALF_WIDTH
from mrrsim.plugins import load_plugin
from mrrsim.resources import configs_dir
from mrrsim.sim.model_terms import ModelTerms

PAPER = configs_dir() / "paper_handtuned.yaml"
load_plugin(str(Path(__file__).resolve().parents[2] / "examples" / "plugins" / "pid_controller.py"))
TUNING = TuningConfig(kp=150.0, kd=15.0, fuzzy_gain=10.0, e_range_deg=2.0, e_dot_range_deg_s=10.0, m=0.45, n=0.55)


def _run(law, ticks=4, batch=1):
    """Torques of a few open-loop ticks of a TrackingController on slowly ramped angles; a law that
    needs model terms gets them from MuJoCo on the perpendicular robot (mrrsim.sim.model_terms)."""
    controller = TrackingController(law, sine(np.pi / 2, 0.05, 2), period=0.01)
    q = np.random.default_rng(3).uniform(-0.05, 0.05, (batch, 2))
    controller.reset(q)
    if controller.model_terms:
        runner, model = controller.runner, robot_model("perpendicular")
        controller.supply(ModelTerms([model] * runner.model_rows.size, runner.model_rows, runner.terms, runner.needs))
    return np.array([controller.step(0.01 * k, q + 0.001 * k) for k in range(1, ticks + 1)])


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_every_controller_type_validates_builds_runs_and_stacks(name):
    """Contract: the type's example entry validates under its own name and round-trips through
    its dump; its law runs with finite torque; rows of differently tuned entries stacked into
    one law give each row what that controller alone gives."""
    kind = CONTROLLERS[name]
    assert kind.config.example is not None, f"{name} gives no example entry for these tests"
    cfg = validate_controller(dict(kind.config.example))
    assert type(cfg) is kind.config and cfg.type == name
    assert validate_controller(cfg.model_dump(mode="json", by_alias=True)) == cfg
    law = kind.build([ControllerRow(cfg, cfg.tuned(TUNING))], 2)
    assert law.model_terms == needs_of(cfg)  # the entry says what its law asks the loop for
    tau = _run(law)
    assert tau.shape == (4, 1, 2) and np.all(np.isfinite(tau))
    if kind.stack_key is None:
        return
    gains = [{"kp": kp, "kd": kp / 10} for kp in (60.0, 150.0, 400.0)] if "kp" in cfg.tuning_keys else [{}] * 3
    rows = [
        ControllerRow(c, c.tuned(TUNING))
        for c in (validate_controller({**kind.config.example, "tuning": g}) for g in gains)
    ]
    assert len({kind.stack_key(r) for r in rows}) == 1
    stacked = _run(kind.build(rows, 2), batch=3)
    for b, row in enumerate(rows):
        alone = _run(kind.build([row], 2), batch=3)[:, b]
        np.testing.assert_allclose(stacked[:, b], alone, rtol=1e-12)


def _paper(**changes):
    data = yaml.safe_load(PAPER.read_text())
    data.update(changes)
    return data


def _load(tmp_path, data, overrides=()):
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_experiment(path, list(overrides))


def test_a_controller_registered_outside_mrrsim_runs_from_yaml(tmp_path):
    """toy_controller.py (one module, one registration) runs from a YAML file beside PD, its
    law's torque and part in the trace; the unknown type is refused with the registered ones."""
    data = _paper(
        robots=["parallel"],
        controllers=[{"name": "PD", "type": "pd"}, {"name": "toy", "type": "toy_scaled_pd", "gain": 0.5, "limit": 5.0}],
    )
    results = {r.controller: r for r in run_suite(_load(tmp_path, data, ["sim.duration=2"]), progress=False)}
    toy = results["toy"].trace
    assert results["toy"].failure is None and np.abs(toy.tau_cmd).max() <= 5.0
    np.testing.assert_array_equal(toy.tau_cmd, toy.controller["u_toy"])
    np.testing.assert_allclose(toy.tau_cmd, np.clip(75.0 * toy.controller["e"] + 7.5 * toy.controller["e_dot"], -5, 5))
    assert "u_toy" not in results["PD"].trace.controller
    data["controllers"][1]["type"] = "toy_unregistered"
    with pytest.raises(ConfigError, match=r"controllers\.1: unknown controller type 'toy_unregistered'; registered: .*toy_scaled_pd; plugins loaded"):
        _load(tmp_path, data)


def test_a_controllers_own_tuning_equals_the_shared_block_set_to_it(tmp_path):
    """IT2 fixed with its own kp, m and fuzzy_gain runs exactly as it does alone under a shared
    block holding those values; PD beside it keeps the shared Kp."""
    own = {"kp": 300.0, "m": 0.2, "fuzzy_gain": [8.0, 12.0]}
    mixed = _paper(robots=["perpendicular"])
    mixed["controllers"][3]["tuning"] = own
    alone = _paper(
        robots=["perpendicular"], controllers=[mixed["controllers"][3] | {"tuning": None}], baseline="IT2 fixed"
    )
    alone["tuning"] = alone["tuning"] | own
    pd_alone = _paper(robots=["perpendicular"], controllers=[{"name": "PD", "type": "pd"}])
    got = {r.controller: r.trace for r in run_suite(_load(tmp_path, mixed, ["sim.duration=2"]), progress=False)}
    want = run_suite(_load(tmp_path, alone, ["sim.duration=2"]), progress=False)[0].trace
    want_pd = run_suite(_load(tmp_path, pd_alone, ["sim.duration=2"]), progress=False)[0].trace
    np.testing.assert_array_equal(got["IT2 fixed"].tau_cmd, want.tau_cmd)
    np.testing.assert_array_equal(got["PD"].tau_cmd, want_pd.tau_cmd)
    assert not np.array_equal(got["IT2 fixed"].tau_cmd, got["T1 fixed"].tau_cmd)


def _fig_4_1(fou):
    """Fig. 4.1's IT2 partition written out as config, by hand (see mrrsim.fuzzy.macvicar_whelan)."""
    terms = [
        {"lower": [None, None, -1.0, -fou], "upper": [None, None, -1.0 + fou, fou]},
        {"lower": [-1.0 + fou, 0.0, 0.0, 1.0 - fou], "upper": [-1.0 - fou, 0.0, 0.0, 1.0 + fou]},
        {"lower": [fou, 1.0, None, None], "upper": [-fou, 1.0 - fou, None, None]},
    ]
    return {"e": terms, "e_dot": terms}


def test_membership_and_consequents_as_config_keys(tmp_path):
    """The default sets written out as config give the same run as the defaults; other
    consequents or sets change it; the values reach the law."""
    data = _paper(
        robots=["parallel"],
        controllers=[{"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}],
        baseline="IT2 fixed",
    )
    explicit = yaml.safe_load(yaml.safe_dump(data))
    explicit["controllers"][0]["membership"] = _fig_4_1(FOU_HALF_WIDTH)
    shifted = yaml.safe_load(yaml.safe_dump(data))
    shifted["controllers"][0]["consequents"] = {"a1": [0.5] * 9, "a2": [0.1] * 9}
    traces = [
        run_suite(_load(tmp_path, d, ["sim.duration=1"]), progress=False)[0].trace for d in (data, explicit, shifted)
    ]
    np.testing.assert_array_equal(traces[0].tau_cmd, traces[1].tau_cmd)
    assert not np.allclose(traces[0].tau_cmd, traces[2].tau_cmd)
    config = _load(tmp_path, shifted)
    law = runs([(config, [0])], 2)[0].run.controller.law
    assert isinstance(law, FuzzyPD) and law.theta0.tolist() == [[0.5] * 9 + [0.1] * 9]


@pytest.mark.parametrize(
    "entry, message",
    [
        (
            {"sets": "it2", "membership": "lower_above_upper"},
            r"controllers\.0\.membership: e\.1 \(ZE\): .*lower",
        ),
        (
            {"sets": "it2", "membership": "gap"},
            r"controllers\.0\.membership\.e_dot: no lower set covers e_dot_n = -0\.1",
        ),
        (
            {"sets": "t1", "membership": "default"},
            r"controllers\.0\.membership: the terms must be T1 sets",
        ),
        (
            {"sets": "it2", "consequents": {"a1": [1.0] * 8}},
            r"controllers\.0\.consequents\.a1: List should have at least 9",
        ),
        ({"sets": "it2", "engine": "bmm"}, r"controllers\.0\.engine: unknown inference engine 'bmm'; registered: eiasc"),
        ({"sets": "it2", "engine": "tsk2"}, r"controllers\.0: engine_params: engine 'tsk2' takes \['q'\]"),
        ({"sets": "it2", "engine": "t1"}, r"controllers\.0\.engine: 't1' is the T1 weighted average"),
        (
            {"sets": "it2", "tuning": {"fou_half_width": 0.7}},
            r"controllers\.0\.tuning\.fou_half_width: Input should be less",
        ),
        (
            {"type": "pd", "tuning": {"m": 0.3}},
            r"controllers\.0\.tuning\.m: a pd controller does not use it",
        ),
        (
            {"type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "engine": "km"},
            r"controllers\.0\.engine: 'km' is not linear in the consequents, so they cannot adapt",
        ),
        (
            {"type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "engine": "wu_mendel"},
            r"controllers\.0\.engine: 'wu_mendel' is not linear",
        ),
    ],
)
def test_bad_controller_entries_name_the_key(tmp_path, entry, message):
    """Sets whose lower MF exceeds the upper one, lower sets that leave part of [-1, 1] unfired,
    sets of the wrong kind, engines and keys that do not fit: errors that name the key."""
    fig = _fig_4_1(0.2)
    memberships = {
        "default": fig,
        "lower_above_upper": {
            **fig,
            "e": [fig["e"][0], {"lower": [-1.0, 0.0, 0.0, 1.0], "upper": [-0.5, 0.0, 0.0, 0.5]}, fig["e"][2]],
        },
        "gap": {  # the lower sets leave (-0.1, 0.1) unfired
            **fig,
            "e_dot": [
                {"lower": [None, None, -1.0, -0.1], "upper": [None, None, -1.0, 0.5]},
                {"lower": [-0.9, -0.5, -0.5, -0.1], "upper": [-1.5, -0.5, -0.5, 0.5]},
                {"lower": [0.1, 1.0, None, None], "upper": [-0.5, 1.0, None, None]},
            ],
        },
    }
    entry = {"name": "x", "type": "fuzzy_fixed", **entry}
    if "membership" in entry:
        entry["membership"] = memberships[entry["membership"]]
    with pytest.raises(ConfigError, match=message):
        _load(tmp_path, _paper(controllers=[entry], baseline="x"))


def test_the_paper_suite_is_one_tracking_group_with_one_stacked_fuzzy_law():
    """Both robots' ten runs share one TrackingController: a Stack of one PD law (2 rows) and one
    fuzzy-PD law (8 rows: T1 and IT2, fixed and varying); a km controller joins as a third law
    of its own engine, batched across its rows."""
    config = load_experiment(PAPER)
    planned = runs([(config, [0, 1])], 2)
    law = planned[0].run.controller.law
    assert all(p.run.controller is planned[0].run.controller for p in planned)
    assert isinstance(law, Stack) and [type(m) for m in law.laws] == [PD, FuzzyPD]
    assert law.laws[1].rows == 8 and law.laws[0].kp.shape == (2, 2)
    km = load_experiment(PAPER, ["controllers.3.engine=km", "controllers.1.engine=km"])
    members = runs([(km, [0, 1])], 2)[0].run.controller.law.laws
    assert [(type(m), getattr(m, "rows", 2)) for m in members] == [(PD, 2), (FuzzyPD, 4), (FuzzyPD, 4)]
    assert {m.engine.name for m in members[1:]} == {"tsk5", "km"}


def test_a_controller_that_cannot_stack_says_so_in_the_log(caplog):
    """A custom law gets one law per run, and the log says so once per controller."""
    config = load_experiment(
        PAPER,
        [
            "controllers=[{name: PD, type: pd}, {name: mine, type: custom, path: 'custom_laws:Scaled', params: {gain: 3}}]"
        ],
    )
    with caplog.at_level(logging.INFO, logger="mrrsim.experiment.build"):
        planned = runs([(config, [0, 1])], 2)
    assert [m for m in caplog.messages if "does not stack" in m] == [
        "controller 'mine' (custom) does not stack: one law per run"
    ]
    assert len(planned[0].run.controller.law.laws) == 3  # PD for both robots, and a law per custom run
