"""mrrsim tune on short real runs: the study against brute force, the effort constraint, equal
budgets, resume, the held-out separation, shared storage, and errors for bad configs. No fake
experiment: every evaluation is a MuJoCo run through the sweep engine, every study a real Optuna
study (in its journal file, or SQLite when shared)."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import optuna
import pytest
import scipy.stats.qmc
import yaml
from optuna.trial import TrialState

import mrrsim.tune.engine as tune_engine
from mrrsim.config import ConfigError, ExperimentConfig, load_experiment, validate
from mrrsim.experiment import run_suite
from mrrsim.tune import run_tune
from mrrsim.config.tune import SamplerConfig
from mrrsim.tune.samplers import SAMPLERS
from mrrsim.tune.study import JOURNAL, sampler, storage

BASE = {
    "name": "tiny",
    "robots": ["parallel"],
    "sim": {"duration": 1.5, "delay_ticks": 1},
    "sensor": {"rate": {"kind": "lowpass", "cutoff_hz": 10.0}},
    "reference": {"kind": "sine", "amplitude_deg": 30.0, "frequency_hz": 0.5},
    "tuning": {
        "kp": 150.0,
        "kd": 15.0,
        "m": 0.45,
        "n": 0.55,
        "fuzzy_gain": 10.0,
        "e_range_deg": 2.0,
        "e_dot_range_deg_s": 10.0,
    },
    "controllers": [{"name": "PD", "type": "pd"}, {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}],
}
TRAINING = {"seeds": [1], "conditions": [{"name": "noisy", "set": {"sensor.noise_std_deg": 0.01}}]}
HELD_OUT = {"seeds": [7, 8], "conditions": [{"name": "noisy", "set": {"sensor.noise_std_deg": 0.01}}]}


def _write(directory: Path, tune: dict, base: dict = BASE) -> Path:
    (directory / "base.yaml").write_text(yaml.safe_dump(base))
    path = directory / "tune.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "base": "base.yaml", **tune}))
    return path


def _kp_study(budget: int) -> dict:
    return {
        "controllers": [{"name": "PD", "space": [{"key": "tuning.kp", "low": 100, "high": 1000, "scale": "log"}]}],
        "budget": budget,
        "sampler": {"kind": "cmaes", "seed": 3, "population": 4},
        "training": TRAINING,
        "held_out": HELD_OUT,
    }


def _pd_run(kp: float) -> tuple[float, np.ndarray]:
    """Brute force, through mrrsim run's own path: PD at ``kp`` under the training condition, its
    objective (Σ MSE over joints) and RMS torques."""
    data = copy.deepcopy(BASE)
    data.update(seed=1, controllers=[{"name": "PD", "type": "pd", "tuning": {"kp": kp}}])
    data["sensor"]["noise_std_deg"] = 0.01
    (result,) = run_suite(validate(data, ExperimentConfig, "brute force"), progress=False)
    if result.failure is not None:
        return math.inf, np.full(2, math.inf)
    return float(result.metrics.mse_deg2.sum()), result.metrics.rms_torque


def test_a_study_finds_the_brute_force_optimum_and_never_reports_a_candidate_that_breaks_the_effort_rule(tmp_path):
    """PD's Kp on a loop with one tick of delay: the MSE falls with Kp, then rises as the loop
    rings (it fails beyond ~1100); the effort rule (RMS torque ≤ 1.05 × the hand-tuned Kp = 150's
    on each joint) cuts the minimum off at about Kp = 450, so the best is on the constraint. The
    oracle: a grid of Kp through the plain runner."""
    outcome = run_tune(_write(tmp_path, _kp_study(budget=40)), out=tmp_path / "out", progress=False)
    _, limit = _pd_run(150.0)
    limit = 1.05 * limit
    grid = np.geomspace(300, 700, 41)
    runs = [_pd_run(kp) for kp in grid]
    feasible = [o for o, rms in runs if np.all(rms <= limit)]
    unconstrained = min(o for o, _ in runs)
    assert min(feasible) > 1.1 * unconstrained  # the rule binds here, so ignoring it would show

    (summary,) = outcome.summaries
    assert summary.evaluations == 40
    best_kp = summary.best_params["tuning.kp"]
    objective, rms = _pd_run(best_kp)
    assert np.all(rms <= limit), "the reported best breaks the effort rule"
    assert objective == pytest.approx(summary.best_objective, rel=1e-12)
    assert objective <= 1.02 * min(feasible)
    # best.yaml runs under mrrsim run and carries the tuned gain
    best = yaml.safe_load((outcome.directory / "best.yaml").read_text())
    assert [c["name"] for c in best["controllers"]] == ["PD", "PD tuned"]
    assert best["controllers"][1]["tuning"]["kp"] == pytest.approx(best_kp)
    # a candidate with a lower objective broke the rule, and was not reported
    study = optuna.load_study(study_name="t:PD tuned", storage=storage(outcome.directory / JOURNAL))
    scores = [t.user_attrs["score"] for t in study.trials]
    infeasible = [s for s in scores if s["objective"] is not None and not s["feasible"]]
    assert any(s["objective"] < summary.best_objective for s in infeasible)


def test_a_candidate_whose_run_fails_ranks_below_every_feasible_one_and_is_never_best(tmp_path):
    """Past Kp ≈ 1100 the delayed loop rings until the run stops at its q̇ limit."""
    tune = _kp_study(budget=7)
    tune["controllers"][0]["space"][0].update(high=3000)
    tune["sampler"] = {"kind": "random", "seed": 0, "population": 6}
    outcome = run_tune(_write(tmp_path, tune), out=tmp_path / "out", progress=False)
    study = optuna.load_study(study_name="t:PD tuned", storage=storage(outcome.directory / JOURNAL))
    failed = [t for t in study.trials if t.user_attrs["score"]["failure"]]
    assert failed and all(t.params["tuning.kp"] > 1000 and not t.user_attrs["score"]["feasible"] for t in failed)
    assert all(_pd_run(t.params["tuning.kp"])[0] == math.inf for t in failed)  # they fail in mrrsim run too
    assert min(t.value for t in failed) > max(t.value for t in study.trials if t.user_attrs["score"]["feasible"])
    assert outcome.summaries[0].best_params["tuning.kp"] < 1000


def _two_controllers(budget: int) -> dict:
    return {
        "controllers": [
            {"name": "PD", "space": [{"key": "tuning.kp", "low": 50, "high": 800, "scale": "log"}]},
            {
                "name": "IT2 fixed",
                "space": [
                    {"key": "tuning.fuzzy_gain", "low": 1, "high": 60, "scale": "log"},
                    {"key": "tuning.m", "low": 0.05, "high": 0.95},
                ],
            },
        ],
        "budget": budget,
        "sampler": {"kind": "cmaes", "seed": 0, "population": 4},
        "effort": {"absolute_nm": 40.0},
        "training": TRAINING,
        "held_out": HELD_OUT,
    }


def _trials(directory: Path) -> dict[str, list[tuple]]:
    where = storage(directory / JOURNAL)
    out = {}
    for summary in optuna.get_all_study_summaries(where):
        study = optuna.load_study(study_name=summary.study_name, storage=where)
        out[summary.study_name] = [(t.number, t.state, t.params, t.value) for t in study.trials]
    return out


def test_budgets_are_equal_and_a_resumed_study_equals_an_uninterrupted_one(tmp_path, monkeypatch):
    """Two controllers, 8 evaluations each. One study runs through; a second is interrupted
    (Ctrl-C) halfway through its third generation's batch, then resumed by running it again: its
    trials equal the first's, parameter for parameter and value for value."""
    config = _write(tmp_path, _two_controllers(budget=8))
    whole = run_tune(config, out=tmp_path / "whole", progress=False)
    assert [s.evaluations for s in whole.summaries] == [8, 8]
    assert "same budget of 8 evaluations" in whole.fairness and "cmaes, seed 0" in whole.fairness

    calls, real = [], tune_engine.execute

    def interrupted(todo, store, *args, **kwargs):  # runs half the batch, then Ctrl-C
        calls.append(len(todo))
        if len(calls) == 3:  # generation 0 (with the baseline's runs), 1, then 2
            real(todo[: len(todo) // 2], store, *args, **kwargs)
            raise KeyboardInterrupt
        return real(todo, store, *args, **kwargs)

    monkeypatch.setattr(tune_engine, "execute", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_tune(config, out=tmp_path / "resumed", progress=False)
    monkeypatch.setattr(tune_engine, "execute", real)
    left = _trials(tmp_path / "resumed")
    assert all(any(state == TrialState.RUNNING for _, state, _, _ in trials) for trials in left.values())
    resumed = run_tune(config, out=tmp_path / "resumed", progress=False)
    before = sum(calls[:2]) + calls[2] // 2  # simulated before the interruption
    assert resumed.evaluated == whole.evaluated - before  # nothing stored is run again
    assert _trials(tmp_path / "resumed") == _trials(tmp_path / "whole")

    again = run_tune(config, out=tmp_path / "whole", progress=False)  # a finished study stays finished
    assert again.evaluated == 0 and [s.evaluations for s in again.summaries] == [8, 8]
    more = run_tune(_write(tmp_path, _two_controllers(budget=11)), out=tmp_path / "whole", progress=False)
    assert [s.evaluations for s in more.summaries] == [11, 11]  # a larger budget continues both equally


@pytest.mark.slow
def test_a_study_killed_mid_way_resumes_to_the_uninterrupted_study(tmp_path):
    """A real SIGKILL of ``mrrsim tune`` once some evaluations are stored (the journal may end in
    a torn line, trials stay RUNNING): run again, its trials equal an uninterrupted study's."""
    import signal
    import subprocess
    import sys
    import time

    config = _write(tmp_path, _two_controllers(budget=6))
    whole = run_tune(config, out=tmp_path / "whole", progress=False)
    killed = tmp_path / "killed"
    script = Path(sys.executable).with_name("mrrsim")
    process = subprocess.Popen(
        [str(script), "tune", str(config), "--out", str(killed), "--quiet"], stderr=subprocess.PIPE
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list((killed / "points").glob("*.json"))) < 4:
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    assert process.returncode == -signal.SIGKILL
    resumed = run_tune(config, out=killed, progress=False)
    assert resumed.evaluated < whole.evaluated  # what was stored is not run again
    # wherever the kill came (an evaluation, a tell, or storing a generation: study.py), the trials
    # equal the uninterrupted study's, number for number, parameter for parameter and value for value
    assert _trials(killed) == _trials(tmp_path / "whole")


def test_held_out_conditions_are_never_evaluated_during_training(tmp_path):
    """From the evaluation log: the baseline and training phases use only training (condition,
    seed) pairs, the held-out phase comes after them and uses only held-out pairs, and every
    evaluated experiment was logged."""
    outcome = run_tune(_write(tmp_path, _two_controllers(budget=5)), out=tmp_path / "out", progress=False)
    log = [json.loads(line) for line in (outcome.directory / "evaluations.jsonl").read_text().splitlines()]
    phases = [e["phase"] for e in log]
    assert set(phases) == {"baseline", "training", "held_out"}
    assert phases.index("held_out") > max(i for i, p in enumerate(phases) if p != "held_out")
    training = {(c["name"], s) for c in TRAINING["conditions"] for s in TRAINING["seeds"]}
    held_out = {(c["name"], s) for c in HELD_OUT["conditions"] for s in HELD_OUT["seeds"]}
    for entry in log:
        pair = (entry["condition"], entry["seed"])
        assert pair in (held_out if entry["phase"] == "held_out" else training), entry
    assert sum(e["phase"] == "training" for e in log) == 2 * 5  # one training run per evaluation
    assert {e["key"] for e in log} == {p.stem for p in (outcome.directory / "points").glob("*.json")}
    text = (outcome.directory / "summary.md").read_text()
    assert "### noisy (2 seeds: 7, 8)" in text and "| parallel | PD tuned |" in text


@pytest.mark.parametrize(
    "change, message",
    [
        ({"key": "tuning.kq", "low": 1, "high": 2}, "unknown key tuning.kq"),
        ({"key": "consequents.a1.9", "low": 0, "high": 1}, r"consequents.a1.9 is not an index of a list of 9"),
        ({"key": "sets", "low": 0, "high": 1}, "sets is 'it2', not a number"),
        ({"key": "tuning.kp", "low": 200, "high": 200}, "empty bounds"),
        ({"key": "tuning.kp", "low": 0, "high": 100, "scale": "log"}, r"log scale needs low > 0"),
        ({"key": "tuning.kp", "low": 200, "high": 300}, r"hand-tuned value 150.*outside \[200, 300\]"),
        ({"key": "tuning.kp.2", "low": 1, "high": 300}, r"tuning.kp.2 is not an index of a list of 2"),
    ],
)
def test_a_bad_search_space_is_an_error_naming_the_key(tmp_path, change, message):
    tune = _two_controllers(budget=4)
    tune["controllers"][1]["space"] = [change]
    with pytest.raises(ConfigError, match=message):
        run_tune(_write(tmp_path, tune), out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()  # nothing ran


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t["controllers"][0].update(name="LQR"), r"'LQR' is not a controller of the base"),
        (
            lambda t: t.update(controllers=[{**t["controllers"][0], "label": "IT2 fixed"}]),
            "a controller of the base already",
        ),
        (lambda t: t["sampler"].update(population=3), "CMA-ES needs a population of at least 4"),
        (lambda t: t.update(held_out=TRAINING), "condition noisy with seed 1 is a training condition"),
        (  # a held-out condition's typo, found before the study runs (it was found after every evaluation)
            lambda t: t.update(held_out={"seeds": [7], "conditions": [{"name": "typo", "set": {"sensor.noise_stdd_deg": 0.02}}]}),
            r"held-out condition typo, seed 7: sensor.noise_stdd_deg: unknown key \(did you mean 'noise_std_deg'\?\)",
        ),
        (
            lambda t: t.update(held_out={"seeds": [7], "conditions": [{"name": "map", "set": {"sensor.noise_std_deg": {"a": 1}}}]}),
            "held-out condition map, seed 7: sensor.noise_std_deg",
        ),
        (lambda t: t["training"]["conditions"][0]["set"].update({"tuning.kp": 3}), "sets the world, not the"),
        (lambda t: t.update(effort={"ratio": 1.0, "absolute_nm": 3}), "exactly one of ratio, absolute_nm"),
        (lambda t: t.update(budget=1), "budget"),
    ],
)
def test_a_bad_tuning_config_is_an_error_naming_what_is_wrong(tmp_path, edit, message):
    """Each before anything runs or is written (validate builds the same Setup)."""
    tune = copy.deepcopy(_two_controllers(budget=4))
    edit(tune)
    with pytest.raises(ConfigError, match=message):
        run_tune(_write(tmp_path, tune), out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()


def test_a_changed_search_is_refused_on_resume(tmp_path):
    run_tune(_write(tmp_path, _two_controllers(budget=2)), out=tmp_path / "out", progress=False)
    tune = _two_controllers(budget=2)
    tune["sampler"]["seed"] = 1
    with pytest.raises(ConfigError, match="was run with another tuning config"):
        run_tune(_write(tmp_path, tune), out=tmp_path / "out", progress=False)


@pytest.mark.slow
def test_two_drivers_sharing_one_storage_spend_exactly_the_budget(tmp_path):
    """Two `mrrsim tune` processes on one SQLite URL, at the same time: each study ends with
    exactly its budget of evaluations between them, and the output says the study was shared."""
    import subprocess
    import sys

    config = _write(tmp_path, _two_controllers(budget=9))
    url = f"sqlite:///{tmp_path / 'shared.db'}"
    drivers = [
        subprocess.Popen(
            [str(Path(sys.executable).with_name("mrrsim")), "tune", str(config), "--storage", url]
            + ["--out", str(tmp_path / d), "--quiet"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for d in ("a", "b")
    ]
    outputs = [d.communicate(timeout=300) for d in drivers]
    assert [d.returncode for d in drivers] == [0, 0], [err for _, err in outputs]
    for summary in optuna.get_all_study_summaries(url):
        study = optuna.load_study(study_name=summary.study_name, storage=url)
        assert len(study.get_trials(states=(TrialState.COMPLETE,))) == 9, summary.study_name
        assert not study.get_trials(states=(TrialState.RUNNING,))
    assert all("not bit-reproducible" in out for out, _ in outputs)


@pytest.mark.parametrize("kind", ["cmaes", "qmc"])
def test_a_driver_stopped_while_storing_a_generation_resumes_to_the_uninterrupted_study(tmp_path, monkeypatch, kind):
    """Generation 1's four trials are stored one journal write each, then the generation is marked
    asked. A stop after 0, 2 or all 4 writes (before the mark) leaves part of it: the next driver
    asks it again, stores the rest, and the study equals an uninterrupted one, trial for trial (its
    number, state, parameters and value); QMC also keeps its place in the sequence."""
    tune = _kp_study(budget=6)
    tune["sampler"]["kind"] = kind
    config = _write(tmp_path, tune)
    run_tune(config, out=tmp_path / "whole", progress=False)
    if kind == "qmc":  # the sequence continues across generations: scipy's scrambled Sobol points 0-4
        kp = np.array([p["tuning.kp"] for _, _, p, _ in _trials(tmp_path / "whole")["t:PD tuned"][1:]])
        seed = int(np.random.SeedSequence([3, 0]).generate_state(1)[0] >> 1)  # (seed, salt), study.sampler
        sobol = scipy.stats.qmc.Sobol(1, scramble=True, seed=seed).random(8).ravel()[:5]
        np.testing.assert_allclose(np.log(kp / 100) / np.log(10), sobol, rtol=1e-12)
    journal = optuna.storages.JournalStorage
    create, mark = journal.create_new_trial, journal.set_study_user_attr
    for written in (0, 2, 4):
        stored = []

        def create_new_trial(self, study_id, template_trial=None):
            if template_trial.user_attrs["generation"] == 1:
                if len(stored) == written:
                    raise KeyboardInterrupt
                stored.append(template_trial.number)
            return create(self, study_id, template_trial)

        def set_study_user_attr(self, study_id, key, value):
            if key == "asked:private" and value["generation"] == 1:
                raise KeyboardInterrupt
            return mark(self, study_id, key, value)

        monkeypatch.setattr(journal, "create_new_trial", create_new_trial)
        monkeypatch.setattr(journal, "set_study_user_attr", set_study_user_attr)
        out = tmp_path / f"stopped-{written}"
        with pytest.raises(KeyboardInterrupt):
            run_tune(config, out=out, progress=False)
        monkeypatch.setattr(journal, "create_new_trial", create)
        monkeypatch.setattr(journal, "set_study_user_attr", mark)
        assert len(stored) == written
        states = [state for _, state, _, _ in _trials(out)["t:PD tuned"]]
        assert states == [TrialState.COMPLETE] + [TrialState.RUNNING] * written
        run_tune(config, out=out, progress=False)
        assert _trials(out) == _trials(tmp_path / "whole"), written


def test_the_best_fuzzy_controllers_are_written_as_fis_or_refused_by_name(tmp_path):
    """A T1 controller on the T1 weighted average (which MATLAB's wtaver is) with one tuned
    consequent: best-<name>.fis carries the tuned aⁱ₁ and evaluates as the tuned controller's base; the
    IT2 controller on TSK5 (an m/n engine) is refused in summary.md, naming the engine."""
    from mrrsim.fuzzy import FuzzySystem
    from mrrsim.fuzzy.io import read_fis

    base = copy.deepcopy(BASE)
    base["controllers"].append({"name": "T1 fixed", "type": "fuzzy_fixed", "sets": "t1", "engine": "t1"})
    tune = {
        "controllers": [
            {"name": "T1 fixed", "space": [{"key": "consequents.a1.4", "low": 0.1, "high": 1.5}]},
            {"name": "IT2 fixed", "space": [{"key": "tuning.fuzzy_gain", "low": 5, "high": 15}]},
        ],
        "budget": 3,
        "sampler": {"kind": "random", "seed": 0, "population": 2},
        "effort": {"absolute_nm": 40.0},
        "training": TRAINING,
    }
    outcome = run_tune(_write(tmp_path, tune, base), out=tmp_path / "out", progress=False)
    path = outcome.directory / "best-T1-fixed-tuned.fis"
    assert path in outcome.files
    summary = (outcome.directory / "summary.md").read_text()
    assert "T1 fixed tuned: best-T1-fixed-tuned.fis" in summary
    assert "IT2 fixed tuned: not written:" in summary and "engine 'tsk5' has no .fis form" in summary
    best = next(s for s in outcome.summaries if s.label == "T1 fixed tuned").best_params["consequents.a1.4"]
    system = read_fis(path)
    assert system.output.mfs[4].params[0] == best  # rule 5's aⁱ₁, as tuned
    config = load_experiment(outcome.directory / "best.yaml")
    cfg = next(c for c in config.controllers if c.name == "T1 fixed tuned")
    x = np.random.default_rng(0).uniform(-1, 1, (500, 2))
    expected = FuzzySystem(cfg.rule_base(cfg.tuned(config.tuning)), "t1").evaluate(x)
    np.testing.assert_allclose(system.evaluate(x), expected, rtol=0, atol=1e-13)


@pytest.mark.parametrize("name", list(SAMPLERS))
def test_every_sampler_proposes_reproducible_candidates_inside_the_space(name):
    """Each registered sampler, built as a generation's is (mrrsim.tune.study.sampler), drives a
    real Optuna study over a log-scaled float and a whole number for three generations of its
    smallest population: every candidate lies inside the bounds, the same seed gives the same
    candidates, another seed other ones."""
    kind = SAMPLERS[name]
    population = max(kind.min_population, 4)
    space = {"kp": optuna.distributions.FloatDistribution(1.0, 100.0, log=True),
             "n": optuna.distributions.IntDistribution(1, 5)}  # fmt: skip

    def candidates(seed: int) -> list[dict]:
        config = SamplerConfig(kind=name, seed=seed, population=population)
        study = optuna.create_study(sampler=sampler(config, 0, discrete=True))
        asked = []
        for generation in range(3):
            study.sampler = sampler(config, generation, discrete=True)
            trials = [study.ask(space) for _ in range(population)]
            for trial in trials:
                study.tell(trial, (np.log(trial.params["kp"]) - 2.0) ** 2 + trial.params["n"])
            asked += [t.params for t in trials]
        return asked

    first = candidates(0)
    assert len(first) == 3 * population
    assert all(1.0 <= c["kp"] <= 100.0 and c["n"] in range(1, 6) for c in first)
    assert candidates(0) == first
    assert candidates(1) != first


def test_an_unknown_sampler_or_too_small_a_population_is_refused_before_anything_runs(tmp_path):
    tune = copy.deepcopy(_two_controllers(budget=4))
    tune["sampler"]["kind"] = "cmaes2"
    with pytest.raises(ConfigError, match=r"sampler.kind: unknown sampler 'cmaes2' \(did you mean 'cmaes'\?\)"):
        run_tune(_write(tmp_path, tune), out=tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()
