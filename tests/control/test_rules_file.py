"""A controller whose rule base comes from a .fis or FML file (rules_file): read at load, run on
the compiled path in the closed loop, its u_fuzzy the file's system (evaluated by the fuzzy core's
NumPy path) at the loop's (e_n, ė_n) times K_u; a file of Tables 4.1-4.2's base runs as the
built-in base does; what the law cannot take is refused at load, naming the key."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from mrrsim.config import ConfigError, load_experiment
from mrrsim.experiment import run_suite
from mrrsim.fuzzy import FuzzySystem, macvicar_whelan_rule_base
from mrrsim.fuzzy.io import SugenoSystem, parse_fis, read_fis, write_fis, write_fml

RULES_FILE = Path(__file__).parents[2] / "examples" / "fuzzy" / "controller_it2.fis"
BASE = {
    "name": "from-file",
    "robots": ["parallel"],
    "sim": {"duration": 1.0},
    "sensor": {"noise_std_deg": 0.01},
    "reference": {"kind": "sine", "amplitude_deg": 30.0, "frequency_hz": 0.5},
    "tuning": {"kp": 150.0, "kd": 15.0, "m": 0.45, "n": 0.55, "fuzzy_gain": 10.0, "e_range_deg": 2.0,
               "e_dot_range_deg_s": 10.0},
    "controllers": [{"name": "PD", "type": "pd"}],
}  # fmt: skip
SHOULDERS = [[None, None, -0.5, 0.0], [-0.5, 0.0, 0.0, 0.5], [0.0, 0.5, None, None]]


def _u_fuzzy_is_the_files(run, system: FuzzySystem, gain: float, order=(0, 1)) -> None:
    """The loop's u_fuzzy = K_u · y(e_n, ė_n), y the file's system on the fuzzy core's NumPy path."""
    c = run.trace.controller
    x = np.stack([c["e_n"], c["e_dot_n"]], axis=-1)[..., list(order)]
    np.testing.assert_allclose(c["u_fuzzy"], gain * system.evaluate(x), rtol=1e-12, atol=1e-12)


def _config(tmp_path: Path, *controllers: dict, base: dict = BASE) -> Path:
    data = copy.deepcopy(base)
    data["controllers"] += list(controllers)
    path = tmp_path / "experiment.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _runs(path: Path, overrides=()):
    return {r.controller: r for r in run_suite(load_experiment(path, overrides), progress=False)}


def test_a_fis_rule_base_runs_in_the_loop_as_the_file_evaluates_it(tmp_path):
    """A 6-rule IT2 base (trapezoids with lags, a Gaussian, a bell; KM, the file's own reduction)
    as a fixed and a varying controller: u_fuzzy = K_u · y(e_n, ė_n) with y the file's system, the
    inputs swapped by rules_inputs; Θ of 2 × 6 entries per joint."""
    (tmp_path / "rules.fis").write_text(RULES_FILE.read_text())
    fixed = {"name": "file", "type": "fuzzy_fixed", "sets": "it2", "rules_file": "rules.fis"}
    swapped = {**fixed, "name": "swapped", "rules_inputs": ["de_n", "e_n"]}
    varying = {"name": "adapted", "type": "fuzzy_varying", "sets": "it2", "lambda": 1.0, "engine": "tsk5",
               "rules_file": "rules.fis"}  # fmt: skip
    config = load_experiment(_config(tmp_path, fixed, swapped, varying))
    entry = next(c for c in config.controllers if c.name == "file")
    assert entry.engine == "km" and Path(entry.rules_file).is_absolute() and "[Rules]" in entry.rules_text
    runs = {r.controller: r for r in run_suite(config, progress=False)}
    system = read_fis(RULES_FILE).fuzzy_system()
    _u_fuzzy_is_the_files(runs["file"], system, config.tuning.fuzzy_gain)
    _u_fuzzy_is_the_files(runs["swapped"], system, config.tuning.fuzzy_gain, (1, 0))
    theta = runs["adapted"].trace.controller["theta"]
    assert theta.shape[-1] == 12 and not np.allclose(theta[-1], theta[0])


def test_tables_4_1_4_2_written_to_a_file_run_as_the_built_in_base(tmp_path):
    """The T1 base of Tables 4.1-4.2 exported by mrrsim (from_rule_base), read back as a rules_file:
    the same torques, bit for bit, as the built-in base with the same engine."""
    base = macvicar_whelan_rule_base("t1")
    span = (-1.0, 1.0)
    write_fis(
        SugenoSystem.from_rule_base(base, "t1", "table", [("e_n", span), ("de_n", span)], ("u", span)),
        tmp_path / "t.fis",
    )
    built = {"name": "built-in", "type": "fuzzy_fixed", "sets": "t1", "engine": "t1"}
    from_file = {"name": "file", "type": "fuzzy_fixed", "sets": "t1", "rules_file": "t.fis"}
    runs = _runs(_config(tmp_path, built, from_file), ["sensor.noise_std_deg=0"])  # one reading for both
    np.testing.assert_array_equal(runs["file"].trace.tau, runs["built-in"].trace.tau)


def test_an_fml_rule_base_runs_too(tmp_path):
    """The file's base made T1 (no lower MFs, a Gaussian for the bell, which FML lacks), written as
    IEEE 1855 FML: the loop's u_fuzzy is that system's."""
    text = RULES_FILE.read_text().replace("TypeReductionMethod='karnikmendel'\n", "")
    text = re.sub(r"\],\[[^\]]*\]", "]", text).replace("'gbellmf',[0.8 2 1]", "'gaussmf',[0.6 1]")
    system = parse_fis(text, "t1.fis")
    write_fml(system, tmp_path / "rules.xml")
    config = load_experiment(
        _config(tmp_path, {"name": "fml", "type": "fuzzy_fixed", "sets": "t1", "rules_file": "rules.xml"})
    )
    (run,) = [r for r in run_suite(config, progress=False) if r.controller == "fml"]
    _u_fuzzy_is_the_files(run, system.fuzzy_system(), config.tuning.fuzzy_gain)


@pytest.mark.parametrize(
    ("edit", "entry", "message"),
    [
        (("Range=[-1 1]", "Range=[-2 2]"), {}, r"input 'e_n' \(e_n\) has Range \[-2.0, 2.0\]; .* must be \[-1 1\]"),
        (("[1 0.5 0]", "[1 0.5 0.1]"), {}, r"output MFs \['NN'\] have a constant term"),
        ((), {"sets": "t1"}, r"the file's sets are IT2; set sets: it2"),
        ((), {"membership": {"e": SHOULDERS, "e_dot": SHOULDERS}}, r"rules_file gives the sets and consequents; drop \['membership'\]"),
        ((), {"rules_inputs": ["e_n", "x"]}, r"the inputs are \['e_n', 'de_n'\], not \['e_n', 'x'\]"),
        (("MF1='N':'gaussmf',[0.6 -1],[0.7 0]", "MF1='N':'gaussmf',[0.6 -1],[0.7 0.3]"), {}, r"rules.fis:\d+: .*lag > 0 is not representable"),
    ],
)  # fmt: skip
def test_what_the_law_cannot_take_is_refused_at_load(tmp_path, edit, entry, message):
    text = RULES_FILE.read_text()
    (tmp_path / "rules.fis").write_text(text.replace(*edit, 1) if edit else text)
    controller = {"name": "file", "type": "fuzzy_fixed", "sets": "it2", "rules_file": "rules.fis", **entry}
    with pytest.raises(ConfigError, match=r"controllers\.1.*" + message):
        load_experiment(_config(tmp_path, controller))


def test_a_missing_rules_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match=r"controllers\.1\.rules_file: no such file: .*nothere.fis"):
        load_experiment(
            _config(tmp_path, {"name": "f", "type": "fuzzy_fixed", "sets": "it2", "rules_file": "nothere.fis"})
        )


def test_the_three_commands_a_matlab_user_needs(tmp_path, capsys):
    """mrrsim fis loads and evaluates a file (the value the file's system gives); mrrsim run takes it
    as a rule base (above); mrrsim export-fis writes a controller back, or refuses an m/n engine by name."""
    from mrrsim.cli import main

    path = RULES_FILE
    assert main(["fis", str(path), "--at", "0.1,-0.2"]) == 0
    expected = read_fis(path).evaluate([0.1, -0.2])
    assert f"y(0.1, -0.2) = {expected:.12g}" in capsys.readouterr().out
    config = _config(tmp_path, {"name": "file", "type": "fuzzy_fixed", "sets": "it2", "rules_file": str(path)})
    out = tmp_path / "back.fis"
    assert main(["export-fis", str(config), "--controller", "file", "--out", str(out)]) == 0
    again = read_fis(out)
    x = np.random.default_rng(1).uniform(-1, 1, (200, 2))
    np.testing.assert_allclose(again.evaluate(x), read_fis(path).evaluate(x), rtol=0, atol=1e-12)
    assert main(["export-fis", str(config), "--controller", "file", "--set", "controllers.1.engine=tsk5"]) == 2
    assert "engine 'tsk5' has no .fis form" in capsys.readouterr().err


@pytest.mark.parametrize("record", ["gather", "copy"])
def test_varying_controllers_of_different_rule_counts_run_side_by_side(tmp_path, monkeypatch, record):
    """A 6-rule file base (Θ of 12) and Tables 4.1-4.2 (Θ of 18), both adapting, in one tracking
    group: the record holds Θ NaN-padded to the wider one, each run's own entries are its own, and
    Θ's drift is measured on them; by the compiled gather, and by the copy per block (forced, as
    tests/control/test_kernels.py forces it)."""
    if record == "copy":
        import mrrsim.sim.buffers as buffers

        monkeypatch.setattr(buffers, "_position", lambda value, workspaces: None)
    (tmp_path / "rules.fis").write_text(RULES_FILE.read_text())
    file = {
        "name": "file",
        "type": "fuzzy_varying",
        "sets": "it2",
        "lambda": 1.0,
        "engine": "tsk5",
        "rules_file": "rules.fis",
    }
    table = {"name": "table", "type": "fuzzy_varying", "sets": "it2", "lambda": 1.0}
    runs = _runs(_config(tmp_path, file, table))
    narrow, wide = runs["file"].trace.controller["theta"], runs["table"].trace.controller["theta"]
    assert narrow.shape[-1] == wide.shape[-1] == 18
    assert np.all(np.isnan(narrow[..., 12:])) and np.all(np.isfinite(narrow[..., :12])) and np.all(np.isfinite(wide))
    theta0 = read_fis(RULES_FILE).rule_base().consequents.coefficients[:, 1:].T.ravel()
    drift = runs["file"].intervals.theta_drift  # max |Θ − Θ₀| per interval, on the run's own 12 entries
    assert np.all(np.isfinite(drift)) and drift.max() == np.abs(narrow[..., :12] - theta0).max()


def test_a_rules_file_controller_needs_only_the_file_its_sets_and_engine_are_the_file_s(tmp_path):
    """No sets: (or engine:) in the entry: an IT2 file gives it2 and its type reduction, a type-1
    file (the same base made T1, as test_an_fml_rule_base_runs_too does) t1; a written sets: that
    contradicts the file is still refused; a dumped entry (every field at its default, as tuning and
    best.yaml write it) validates again."""
    (tmp_path / "rules.fis").write_text(RULES_FILE.read_text())
    text = RULES_FILE.read_text().replace("TypeReductionMethod='karnikmendel'\n", "")
    text = re.sub(r"\],\[[^\]]*\]", "]", text).replace("'gbellmf',[0.8 2 1]", "'gaussmf',[0.6 1]")
    (tmp_path / "t1.fis").write_text(text)
    config = load_experiment(
        _config(tmp_path, {"name": "it2", "type": "fuzzy_fixed", "rules_file": "rules.fis"},
                {"name": "t1", "type": "fuzzy_fixed", "rules_file": "t1.fis"})  # fmt: skip
    )
    entries = {c.name: c for c in config.controllers}
    assert (entries["it2"].sets, entries["it2"].engine) == ("it2", "km")
    assert (entries["t1"].sets, entries["t1"].engine) == ("t1", "t1")
    dumped = entries["it2"].model_dump(mode="json", by_alias=True, exclude_none=True)
    assert "consequents" in dumped  # the default, which the user did not write
    load_experiment(_config(tmp_path, {**dumped, "name": "again"}))
    with pytest.raises(ConfigError, match=r"drop \['consequents'\]"):  # one the user did write
        load_experiment(_config(tmp_path, {**dumped, "name": "mine", "consequents": {"a1": [1.0] * 9, "a2": [1.0] * 9}}))
