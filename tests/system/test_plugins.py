"""Plugins from the command line: the PID example through its config's plugins: entry, --plugin,
installed entry points, every other registry, the import failures, and reset's timing in-process,
in a stack, on a Dask worker and after a resume."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from mrrsim.cli import main
from mrrsim.control.runner import members_of
from mrrsim.control.stack import Stack
from mrrsim.plugins import load_plugin

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "plugins" / "pid.yaml"
PLUGINS = ROOT / "tests" / "plugins"
pid = load_plugin(str(ROOT / "examples" / "plugins" / "pid_controller.py"))


def _results(directory: Path) -> dict[tuple[str, str], dict]:
    (run,) = [p for p in directory.iterdir() if p.is_dir()]
    return {(r["robot"], r["controller"]): r for r in json.loads((run / "results.json").read_text())["runs"]}


def test_the_pid_law_by_hand():
    """Kp e + Ki ∫e dt + Kd ė on hand-worked ticks, and the integral's clamp at 5 deg·s."""
    law = pid.PID(np.full((1, 1), 150.0), np.full((1, 1), 100.0), np.full((1, 1), 15.0), np.full((1, 1), 0.0872665))
    law.reset(1, 1)
    for _ in range(3):
        tau, parts = law(np.full((1, 1), 0.01), np.full((1, 1), 0.02), 0.01)
    # ∫e dt = 3 × 0.01 × 0.01 = 3e-4 rad·s; τ = 150·0.01 + 100·3e-4 + 15·0.02 = 1.5 + 0.03 + 0.3
    assert tau[0, 0] == pytest.approx(1.83) and parts["u_i"][0, 0] == pytest.approx(0.03)
    for _ in range(20):  # 1 rad for 0.2 s would be 0.2 rad·s: held at 0.0872665
        tau, parts = law(np.ones((1, 1)), np.zeros((1, 1)), 0.01)
    assert parts["u_i"][0, 0] == pytest.approx(8.72665) and tau[0, 0] == pytest.approx(158.72665)
    law.reset(1, 1)
    assert law(np.full((1, 1), 0.01), np.zeros((1, 1)), 0.01)[1]["u_i"][0, 0] == pytest.approx(0.01)


def test_the_pid_example_runs_from_the_cli_through_its_plugins_entry(mrrsim_cli, tmp_path):
    """examples/plugins/pid.yaml names its plugin; the console script runs it with no flag, and
    integral action takes most of PD's tracking error away at the same gains and effort."""
    out = mrrsim_cli(
        "run", str(EXAMPLE), "--set", "sim.duration=4", "--robots", "parallel", "--no-record", "--no-figures",
        "--quiet", "--logs", str(tmp_path),
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "| PID |" in out.stdout and "Beside Table" not in out.stdout
    runs = _results(tmp_path)
    pd, pid_run = runs["parallel", "PD"], runs["parallel", "PID"]
    assert all(p < 0.5 * d for p, d in zip(pid_run["mse_deg2"], pd["mse_deg2"]))
    assert all(p < 1.2 * d for p, d in zip(pid_run["rms_torque_nm"], pd["rms_torque_nm"]))
    (run,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    saved = yaml.safe_load((run / "config.yaml").read_text())
    assert saved["plugins"] == [str(ROOT / "examples" / "plugins" / "pid_controller.py")]  # absolute


def _reset_log(path: Path) -> dict[str, dict]:
    """Each built law's shape, its resets and whether its first call came after one."""
    laws: dict[str, dict] = {}
    for line in path.read_text().splitlines():
        event, key, *shape = line.split()
        law = laws.setdefault(key, {"resets": [], "called_after_reset": None})
        if event == "built":
            law["shape"] = tuple(map(int, shape))
        elif event == "reset":
            law["resets"].append(tuple(map(int, shape)))
        elif event == "call":
            law["called_after_reset"] = bool(law["resets"])
        elif event == "in":
            law["process"] = shape[0]
    return laws


def check_resets(path: Path) -> int:
    """reset's contract: once per built law, with (its rows, J), before its first call; the laws counted."""
    laws = _reset_log(path)
    for key, law in laws.items():
        assert law["resets"] == [law["shape"]], (key, law)
        assert law["called_after_reset"] in (True, None), (key, law)
    return len(laws)


def _stacked_config(tmp_path: Path) -> Path:
    """PD, IT2 fixed and two counting PIDs on one robot: one tracking group, one Stack."""
    document = yaml.safe_load(EXAMPLE.read_text())
    document.update(
        plugins=[str(PLUGINS / "counting_pid.py")],
        robots=["parallel"],
        sim={"duration": 0.3},
        controllers=[
            {"name": "PD", "type": "pd"},
            {"name": "PID a", "type": "counting_pid", "ki": 300.0},
            {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"},
            {"name": "PID b", "type": "counting_pid", "ki": [100.0, 200.0]},
        ],
    )
    path = tmp_path / "stacked.yaml"
    path.write_text(yaml.safe_dump(document))
    return path


def test_reset_runs_once_per_built_law_before_its_first_call_in_a_stack(tmp_path, monkeypatch, capsys):
    log = tmp_path / "resets.log"
    monkeypatch.setenv("MRRSIM_RESET_LOG", str(log))
    config = _stacked_config(tmp_path)
    assert main(["run", str(config), "--no-record", "--no-figures", "--quiet", "--logs", str(tmp_path / "a")]) == 0
    laws = _reset_log(log)
    assert [law["shape"] for law in laws.values()] == [(2, 2)]  # both PIDs stacked into one law of 2 rows
    assert check_resets(log) == 1

    # A Stack that does not forward reset to a user's law (a mutant of Stack.reset): the check catches it.
    log.unlink()

    def skipping(self, batch, n_joints):
        placed = []
        for law, index in zip(self.laws, self.index):
            if hasattr(law, "kernels"):  # mrrsim's laws only
                law.reset(index.size, n_joints)
            for member in members_of(law, index.size):
                member.bind(index[member.rows])
                placed.append(member)
        self._packed(placed)

    monkeypatch.setattr(Stack, "reset", skipping)
    main(["run", str(config), "--no-record", "--no-figures", "--quiet", "--logs", str(tmp_path / "b")])
    with pytest.raises(AssertionError):
        check_resets(log)


def _sweep_file(tmp_path: Path) -> Path:
    base = _stacked_config(tmp_path)
    data = yaml.safe_load(base.read_text())
    del data["plugins"]  # the sweep gets its plugin from --plugin alone
    base.write_text(yaml.safe_dump(data))
    sweep = {"name": "pid", "base": str(base), "axes": [{"key": "tuning.kp", "values": [140.0, 150.0]}]}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(sweep))
    return path


@pytest.mark.slow
def test_a_plugin_reaches_dask_workers_and_a_resumed_sweep_without_the_flag(tmp_path, mrrsim_cli, monkeypatch):
    """--plugin on the first run (on a LocalCluster); the resume, a fresh process without the flag,
    loads it from the saved sweep.yaml; reset's contract holds on the worker and after the resume."""
    log = tmp_path / "resets.log"
    monkeypatch.setenv("MRRSIM_RESET_LOG", str(log))
    sweep, out = _sweep_file(tmp_path), tmp_path / "out"
    plugin = os.path.relpath(PLUGINS / "counting_pid.py")
    first = mrrsim_cli("sweep", str(sweep), "--out", str(out), "--workers", "1", "--plugin", plugin, "--quiet")
    assert first.returncode == 0, first.stderr
    assert "2 points: 2 run, 0 already stored, 0 failed" in first.stdout
    (built,) = _reset_log(log).values()  # both points in one lock-step batch: one law of 4 rows
    assert built["shape"] == (4, 2) and built["process"].startswith("Dask_Worker"), built  # on the worker
    next(iter((out / "points").glob("*.json"))).unlink()
    resumed = mrrsim_cli("sweep", str(sweep), "--out", str(out), "--quiet", process=True)  # no plugin loaded yet
    assert resumed.returncode == 0, resumed.stderr
    assert "2 points: 1 run, 1 already stored, 0 failed" in resumed.stdout
    assert check_resets(log) == 2  # on the worker one law of both points' PIDs, then one for the resumed point
    assert sorted(law["shape"] for law in _reset_log(log).values()) == [(2, 2), (4, 2)]
    bare = mrrsim_cli("sweep", str(sweep), "--out", str(tmp_path / "fresh"), "--quiet", process=True)
    assert bare.returncode == 2 and "unknown controller type 'counting_pid'" in bare.stderr


def _entry_point_env(tmp_path: Path) -> dict[str, str]:
    """An installed distribution (a .dist-info on PYTHONPATH) with a working and a broken entry point."""
    dist = tmp_path / "site" / "mrrsim_demo-0.1.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: mrrsim-demo\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(
        "[mrrsim.plugins]\npid = pid_controller\nbroken = mrrsim_demo_missing_module\n"
    )
    path = os.pathsep.join([str(tmp_path / "site"), str(ROOT / "examples" / "plugins")])
    return {**os.environ, "PYTHONPATH": path}


def test_an_installed_entry_point_loads_at_start_and_a_broken_one_only_warns(tmp_path):
    config = yaml.safe_load(EXAMPLE.read_text())
    del config["plugins"]  # the type comes from the entry point alone
    path = tmp_path / "pid.yaml"
    path.write_text(yaml.safe_dump(config))
    script = Path(sys.executable).with_name("mrrsim")
    out = subprocess.run(
        [str(script), "validate", str(path)], capture_output=True, text=True, env=_entry_point_env(tmp_path)
    )
    assert out.returncode == 0, out.stderr
    assert "valid experiment config: 2 robot(s) × 3 controller(s)" in out.stdout
    assert (
        "warning: mrrsim: plugin entry point broken (mrrsim_demo_missing_module) failed to load and is skipped: "
        "ModuleNotFoundError: No module named 'mrrsim_demo_missing_module'"
    ) in out.stderr


def test_a_plugin_that_fails_to_import_exits_2_with_one_line(tmp_path, capsys):
    broken = tmp_path / "broken.py"
    broken.write_text("x = 1 / 0\n")
    config = yaml.safe_load(EXAMPLE.read_text())
    config["plugins"] = ["broken.py"]
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["validate", str(path)]) == 2
    assert capsys.readouterr().err == (
        f"mrrsim validate: {path}: plugins.0: plugin '{broken}' cannot be imported: ZeroDivisionError: division by "
        "zero\n"
    )
    assert main(["run", str(EXAMPLE), "--plugin", "mrrsim_no_such_plugin"]) == 2
    assert capsys.readouterr().err == (
        "mrrsim run: --plugin: plugin 'mrrsim_no_such_plugin' cannot be imported: ModuleNotFoundError: No module "
        "named 'mrrsim_no_such_plugin'\n"
    )


def test_an_unknown_type_names_the_plugins_loaded_and_how_to_add_one(tmp_path, capsys):
    config = yaml.safe_load(EXAMPLE.read_text())
    config["plugins"] = [str(EXAMPLE.parent / "pid_controller.py")]
    config["controllers"][1]["type"] = "pidd"
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: controllers.1: unknown controller type 'pidd' (did you mean 'pid'?); registered: " in err
    assert "plugins loaded: " in err and str(ROOT / "examples" / "plugins" / "pid_controller.py") in err
    assert "a plugin adds one: `plugins: [my_module or my_file.py]` in the config, --plugin MODULE, or an entry " in err


def test_every_other_registry_takes_a_plugin_through_its_own_call(tmp_path, capsys):
    """An engine (TSK5's kernel at m = n = 0.5: the same run as tsk5 with m = n = 0.5), a sink (its
    file holds every tick), a robot module, a stability case, the rate estimator the runs use and
    the sampler a tuning config names, all from one plugins: entry."""
    plugin = str(PLUGINS / "every_registry.py")
    config = yaml.safe_load(EXAMPLE.read_text())
    config.update(
        plugins=[plugin],
        sim={"duration": 0.5},
        record={"sinks": ["times"]},
        sensor={**config.get("sensor", {}), "rate": {"kind": "two_tick"}},
        tuning={**config["tuning"], "m": 0.5, "n": 0.5},
        controllers=[
            {"name": "PD", "type": "pd"},
            {"name": "half", "type": "fuzzy_fixed", "sets": "it2", "engine": "tsk5_half"},
            {"name": "tsk5", "type": "fuzzy_fixed", "sets": "it2", "engine": "tsk5"},
        ],
        robots=[
            {
                "name": "ballasted",
                "modules": [
                    {"name": "base", "module": "base"},
                    {"name": "joint1", "module": "joint"},
                    {"name": "link1", "module": "link"},
                    {"name": "joint2", "module": "joint"},
                    {"name": "link2", "module": "link"},
                    {"name": "weight", "module": "ballast", "params": {"mass": 2.0}},
                ],
            }
        ],
    )
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["run", str(path), "--no-figures", "--quiet", "--logs", str(tmp_path / "logs")]) == 0
    runs = _results(tmp_path / "logs")
    assert runs["ballasted", "half"]["mse_deg2"] == runs["ballasted", "tsk5"]["mse_deg2"]
    (run,) = [p for p in (tmp_path / "logs").iterdir() if p.is_dir()]
    times = np.loadtxt(run / "ballasted__half.times.txt")
    assert times.size == 50 and times[0] == 0.0
    case = tmp_path / "toy.yaml"
    case.write_text(yaml.safe_dump({"plugins": [plugin], "kind": "toy", "name": "toy", "a": -2.0}))
    capsys.readouterr()
    assert main(["stability", str(case), "--logs", str(tmp_path / "logs")]) == 0
    assert "x' = -2 x is stable" in capsys.readouterr().out
    study = {"plugins": [plugin], "name": "p", "base": str(path), "budget": 4, "sampler": {"kind": "shuffled"},
             "controllers": [{"name": "PD", "space": [{"key": "tuning.kp", "low": 100, "high": 1000}]}]}  # fmt: skip
    (tmp_path / "tune.yaml").write_text(yaml.safe_dump(study))
    assert main(["validate", str(tmp_path / "tune.yaml")]) == 0, capsys.readouterr().err
    assert "valid tune config" in capsys.readouterr().out


def test_an_engine_or_tnorm_without_a_compiled_kernel_is_refused():
    from mrrsim.fuzzy import closed_form
    from mrrsim.fuzzy.engines import ENGINES, Engine
    from mrrsim.fuzzy.tnorm import TNORMS

    new = Engine("mine", lambda *a: 0.0, (), False, "", None, weights=closed_form.tsk1_weights)
    with pytest.raises(ValueError, match=r"inference engine 'mine' has no compiled kernel: Engine.kernel must be"):
        ENGINES.register("mine", new)
    with pytest.raises(ValueError, match=r"t-norm 'lukasiewicz' has no branch in the compiled firing"):
        TNORMS.register("lukasiewicz", np.maximum)
    assert "mine" not in ENGINES and "lukasiewicz" not in TNORMS


def test_a_plugin_file_named_as_a_module_is_answered_with_how_to_name_it(tmp_path, monkeypatch):
    """--plugin pid_plugin with pid_plugin.py in the working directory: the message says to give
    the file as pid_plugin.py."""
    from mrrsim.plugins import PluginError, load_plugin

    (tmp_path / "pid_plugin_here.py").write_text("X = 1\n")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(PluginError, match=r"pid_plugin_here.py is a file here: give it as --plugin pid_plugin_here.py"):
        load_plugin("pid_plugin_here")
    with pytest.raises(PluginError) as elsewhere:
        load_plugin("no_such_plugin_anywhere")
    assert "is a file here" not in str(elsewhere.value)
