"""Contract tests over every registry and every shipped config, in the manner of dm_control's
suite/tests/domains_test.py: what each entry promises, checked for all of them.

The engines' contracts are in test_system.py and the controller types' in test_controllers.py;
here: robot modules, stability cases, and every YAML file under configs/.
"""

from __future__ import annotations

import ast
import inspect
import typing
from pathlib import Path

import numpy as np
import pytest
import yaml

from mrrsim.config import load_experiment, load_robot, read_yaml, standard_robot, validate
from mrrsim.config.robustness import example_schema
from mrrsim.control import PD, RATE_ESTIMATORS, TrackingController, rate_filter, sine
from mrrsim.control.rate import validate_rate
from mrrsim.experiment import run_suite
from mrrsim.experiment.recording import SuiteRecorder, recording_stem
from mrrsim.record import SINKS
from mrrsim.resources import configs_dir
from mrrsim.robot import MODULES, RobotDescription, RobotReadout, build, parameter_table
from mrrsim.stability.cases import CASES
from mrrsim.sweep.points import points
from mrrsim.sweep.run import load_sweep
from mrrsim.tune.calibrate import load_calibrate
from mrrsim.tune.engine import Setup
from mrrsim.tune.run import load_tune
from import_graph import circles, imports, modules, private_imports

CONFIGS = sorted(p.relative_to(configs_dir()).as_posix() for p in configs_dir().rglob("*.yaml"))
STANDARD = ("parallel", "perpendicular", "three_joint")


def _instance_of(kind: str) -> tuple[RobotDescription, str]:
    """A shipped robot and the name of one of its modules of ``kind``."""
    for name in STANDARD:
        description = standard_robot(name)
        for spec in description.modules:
            if spec.module == kind:
                return description, spec.name
    raise AssertionError(f"no shipped robot uses a {kind} module")


@pytest.mark.parametrize("kind", sorted(MODULES))
def test_every_robot_module_compiles_and_each_parameter_override_reaches_the_model(kind):
    """Contract: a shipped robot uses the kind, compiles, and every field of its Params, set to a
    new value, is what the parameter table reads back from the assembled MJCF."""
    description, instance = _instance_of(kind)
    model = build(description)[0]
    assert RobotReadout.from_model(model).n_joints >= 1
    table = {(i, p): v for i, _, p, v, _ in parameter_table(description)}
    fields = MODULES[kind].params.model_fields
    assert fields and {p for i, p in table if i == instance} >= set(fields)
    document = description.model_dump(mode="json")
    for spec in document["modules"]:
        if spec["name"] == instance:
            spec["params"] = {f: round(table[instance, f] * 0.9 + 0.01, 6) for f in fields}
    changed = RobotDescription.model_validate(document)
    build(changed)  # MuJoCo accepts the new values
    new = {(i, p): v for i, _, p, v, _ in parameter_table(changed)}
    for f in fields:
        assert new[instance, f] == pytest.approx(round(table[instance, f] * 0.9 + 0.01, 6), rel=1e-9), f


@pytest.mark.parametrize("kind", sorted(CASES))
def test_every_stability_case_has_a_shipped_config_and_the_case_interface(kind):
    """Contract: a shipped config of the kind validates with the case's schema, and its analyse(case)
    returns a result with markdown() and plot(directory)."""
    schema, analyse = CASES[kind]
    shipped = [p for p in CONFIGS if p.startswith("stability/") and read_yaml(configs_dir() / p).get("kind") == kind]
    assert shipped, f"no config under configs/stability/ is of kind {kind!r}"
    for p in shipped:
        validate(read_yaml(configs_dir() / p), schema, p)
    assert len(inspect.signature(analyse).parameters) == 1
    result = typing.get_type_hints(analyse)["return"]
    for name, arity in (("markdown", 1), ("plot", 2)):
        method = getattr(result, name)
        assert callable(method) and len(inspect.signature(method).parameters) == arity, name


def _is_experiment(data) -> bool:
    return isinstance(data, dict) and "controllers" in data and ("tuning" in data or "extends" in data)


@pytest.mark.parametrize("path", CONFIGS)
def test_every_shipped_config_validates_and_an_experiment_runs_one_second(path):
    """Contract: each file under configs/ validates as what its folder says it is; an experiment
    config also runs every robot × controller for 1 s without a failure; a sweep's points expand; a
    tuning study's spaces resolve."""
    full = configs_dir() / path
    data = yaml.safe_load(full.read_text())
    folder = path.split("/")[0] if "/" in path else ""
    if folder == "robots":
        assert RobotReadout.from_model(build(load_robot(full))[0]).n_joints >= 2
    elif folder == "stability":
        schema, _ = CASES[data["kind"]]
        validate(data, schema, path)
    elif folder == "robustness":
        validate(data, example_schema(data), path)
    elif folder == "sweeps":
        sweep = load_sweep(full)
        assert len(points(sweep, full.parent)) >= 2
    elif folder == "tune":  # every space resolves on its base and every start validates on every training run
        setup = Setup(load_tune(full), full.parent)
        assert setup.spaces and setup.training and setup.held_out
    elif folder == "calibrate" and "tolerance" in data:  # every variant's start validates; the protocol's experiment exists
        config = load_calibrate(full)
        assert Setup(config, full.parent).spaces
        if config.protocol is not None:
            assert _is_experiment(read_yaml(full.parent / config.protocol.experiment))
    else:  # an experiment, at the top or beside the calibration that runs it
        assert _is_experiment(data), f"{path}: not an experiment config, and in no folder of another kind"
        config = load_experiment(full, ["sim.duration=1"])
        results = run_suite(config, progress=False)
        assert len(results) == len(config.robots) * len(config.controllers)
        for r in results:
            assert r.failure is None and np.all(np.isfinite(r.metrics.mse_deg2)), (r.robot, r.controller, r.failure)


@pytest.mark.parametrize("name", sorted(SINKS))
def test_every_recording_sink_writes_every_tick_that_its_formats_reader_reads_back(name, tmp_path):
    """Contract: a sink named in record.sinks gets one file per run, named by its suffix, written in
    blocks that end mid-run (37 ticks); after close, the format's own reader finds every tick's time,
    exactly, and a second close changes nothing."""
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=0.5", f"record.sinks=[{name}]"])
    recorder = SuiteRecorder(tmp_path, config)
    results = run_suite(config, progress=False, on_block=recorder, block_ticks=37)
    recorder.close(complete=True)
    entry = SINKS[name]
    written = sorted(tmp_path.glob(f"*{entry.suffix}"))
    assert written == sorted(Path(f"{recording_stem(tmp_path, r.robot, r.controller)}{entry.suffix}") for r in results)
    sizes = [p.stat().st_size for p in written]
    recorder.close(complete=True)
    assert [p.stat().st_size for p in written] == sizes
    for result in results:
        times = entry.read_times(Path(f"{recording_stem(tmp_path, result.robot, result.controller)}{entry.suffix}"))
        np.testing.assert_allclose(times, result.trace.t, rtol=0, atol=1e-9)  # ns stamps where the format keeps them


def test_an_unknown_sink_is_refused_before_anything_is_written(tmp_path):
    from mrrsim.config import ConfigError
    from mrrsim.experiment import run

    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["record.sinks=[mcap,hdf5]"])
    with pytest.raises(ConfigError, match=r"unknown recording sink 'hdf5'; registered: mcap, parquet, rerun"):
        run(config, logs=tmp_path, progress=False)
    assert not list(tmp_path.iterdir())
    with pytest.raises(ConfigError, match="each sink at most once"):
        load_experiment(configs_dir() / "paper_handtuned.yaml", ["record.sinks=[mcap,mcap]"])


#: docs/architecture.md's ranks: a layer imports only layers of a lower rank.
RANKS = {
    "resources": 0,
    "frames": 0,
    "progress": 0,
    "plots": 0,
    "registry": 0,
    "fuzzy": 1,
    "plugins": 1,
    "control": 2,
    "robot": 2,
    "config": 3,
    "sim": 4,
    "robustness": 4,
    "stability": 4,
    "analysis": 5,
    "record": 5,
    "experiment": 6,
    "sweep": 7,
    "tune": 8,
    "identify": 8,
    "cli": 9,
}

#: What a layer must not import even where the ranks would allow it (docs/architecture.md lists the
#: same): (layer, module prefix, why).
FORBIDDEN = [
    ("fuzzy", "mujoco", "the fuzzy core knows nothing of robots"),
    ("control", "mujoco", "a controller runs the same in the simulator and on a robot"),
    ("sim", "mcap", "the loop knows no file format"),
    ("sim", "rerun", "the loop knows no file format"),
    ("sim", "foxglove", "the loop knows no file format"),
    ("record", "mrrsim.robot", "record writes the frames and poses it is handed (mrrsim.frames)"),
    ("record", "mrrsim.control", "record writes what it is handed"),
    ("stability", "mrrsim.record", "stability returns results; its plots use mrrsim.plots"),
    ("stability", "mrrsim.robot", "stability builds on fuzzy; its UUB takes PlantBounds"),
    ("stability", "mrrsim.sim", "stability builds on fuzzy, not on the simulator"),
    ("robustness", "mrrsim.record", "robustness returns results"),
    ("robustness", "mrrsim.robot", "robustness builds on fuzzy"),
    ("robustness", "mrrsim.sim", "robustness builds on fuzzy, not on the simulator"),
]


PACKAGE = Path(__file__).resolve().parent.parent / "mrrsim"


def _imports() -> list[tuple[Path, str, str]]:
    """(file, its layer, a module it imports) for every import in mrrsim, at module level or inside
    a function: other packages' by their absolute names, mrrsim's own resolved by
    tests/import_graph.py (relative imports and ``from mrrsim import x`` included)."""
    files = modules(PACKAGE)
    out = []
    for source, path in files.items():
        layer = source.split(".")[1] if "." in source else "__init__"
        for node in ast.walk(ast.parse(path.read_text())):
            names = [node.module] if isinstance(node, ast.ImportFrom) and node.module and not node.level else []
            names += [a.name for a in node.names] if isinstance(node, ast.Import) else []
            out += [(path.relative_to(PACKAGE), layer, n) for n in names if n.split(".")[0] != "mrrsim"]
    for edge in imports(PACKAGE):
        layer = edge.source.split(".")[1] if "." in edge.source else "__init__"
        out.append((files[edge.source].relative_to(PACKAGE), layer, edge.target))
    return out


def test_no_layer_imports_a_layer_above_it():
    """Every mrrsim import (module level or inside a function) goes to the same layer or a lower
    rank, and the map in docs/architecture.md lists every layer."""
    package = Path(__file__).resolve().parent.parent / "mrrsim"
    layers = {p.stem if p.is_file() else p.name for p in package.iterdir() if p.suffix == ".py" or p.is_dir()}
    layers -= {"__init__", "__pycache__", "models", "configs"}
    assert layers == set(RANKS), "a layer is missing from RANKS (and docs/architecture.md)"
    upward = []
    for path, layer, name in _imports():
        other = name.split(".")[1] if name.startswith("mrrsim.") else None
        if layer != "__init__" and other in RANKS and other != layer and RANKS[other] >= RANKS[layer]:
            upward.append(f"{path} imports {name}")
    assert not upward, upward
    text = (package.parent / "docs" / "architecture.md").read_text()
    for layer, rank in RANKS.items():
        assert f"| {rank} | `mrrsim.{layer}` |" in text, layer


def test_no_layer_makes_a_forbidden_import():
    """The forbidden imports, each with its reason; docs/architecture.md lists every one."""
    found = [
        f"{path} imports {name}: {why}"
        for path, layer, name in _imports()
        for banned_layer, prefix, why in FORBIDDEN
        if layer == banned_layer and (name == prefix or name.startswith(prefix + "."))
    ]
    assert not found, found
    text = (Path(__file__).resolve().parent.parent / "docs" / "architecture.md").read_text()
    for layer, prefix, _ in FORBIDDEN:
        assert f"| `{layer}` | `{prefix}` |" in text, (layer, prefix)


def test_no_import_circle_and_no_private_name_taken_from_another_module():
    """No modules of the house import one another round (inside a layer or across), counting
    imports inside functions, which hide a circle from Python but not from a reader; and no module
    takes another's ``_private`` name."""
    edges = imports(PACKAGE)
    assert len(edges) > 500  # the graph holds the house's imports
    assert circles(edges) == []
    assert private_imports(edges) == []


def test_a_planted_circle_and_a_planted_private_import_are_found(tmp_path):
    """The checks above on a package written here: ``a`` imports ``b`` relatively at module level,
    ``b`` imports ``a`` through the package's face inside a function, ``c`` takes ``a._hidden``."""
    package = tmp_path / "mrrsim"
    (package / "layer").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "layer" / "__init__.py").write_text("")
    (package / "layer" / "a.py").write_text("from . import b\n_hidden = 1\n")
    (package / "layer" / "b.py").write_text("def f():\n    from mrrsim.layer import a\n")
    (package / "layer" / "c.py").write_text("from .a import _hidden\n")
    edges = imports(package)
    assert circles(edges) == [["mrrsim.layer.a", "mrrsim.layer.b"]]
    assert private_imports(edges) == ["mrrsim.layer.c:1 imports mrrsim.layer.a._hidden"]
    (package / "layer" / "b.py").write_text("def f():\n    import mrrsim.layer\n")  # its own package: no circle
    assert circles(imports(package)) == []


#: docs/architecture.md's rule: a function's body, after its docstring, is at most this many lines
#: (from its first statement to the end of its last, blank lines and comments included).
FUNCTION_LINES = 60
#: Functions allowed past it, by "file:function", with the reason (none today).
LONG_FUNCTIONS: dict[str, str] = {}


def _body_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    body = node.body
    first = body[0]
    if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) and isinstance(first.value.value, str):
        body = body[1:]
    return body[-1].end_lineno - body[0].lineno + 1 if body else 0


def test_no_function_is_over_60_lines_and_no_command_unit_over_150():
    """The 60-line rule over every function of the house (nested ones included), with its
    exceptions named; each command unit of mrrsim.cli (its class, from ``class`` to its end) is at
    most 150 lines."""
    long = []
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _body_lines(node) > FUNCTION_LINES:
                where = f"{path.relative_to(PACKAGE)}:{node.name}"
                if where not in LONG_FUNCTIONS:
                    long.append(f"{where} ({_body_lines(node)} lines)")
    assert not long, long
    from mrrsim.cli import COMMANDS

    for command in COMMANDS:
        lines, _ = inspect.getsourcelines(command)
        assert len(lines) <= 150, f"{command.name}: {len(lines)} lines"
    planted = ast.parse('def f():\n    """doc"""\n' + "    x = 1\n" * 61).body[0]
    assert _body_lines(planted) == 61


#: Each registry's contract test: a test (by its name, in tests/) that runs every entry.
CONTRACTS = {
    "inference engine": "test_every_engine_evaluates_any_batch_shape",
    "t-norm": "test_every_tnorm_fires_the_kernel_as_the_rule_base_does",
    "controller type": "test_every_controller_type_validates_builds_runs_and_stacks",
    "robot module": "test_every_robot_module_compiles_and_each_parameter_override_reaches_the_model",
    "recording sink": "test_every_recording_sink_writes_every_tick_that_its_formats_reader_reads_back",
    "stability case": "test_every_stability_case_has_a_shipped_config_and_the_case_interface",
    "rate estimator": "test_every_rate_estimator_is_stable_and_recovers_a_constant_rate",
    "certificate family": "test_every_certificate_family_is_sound_on_every_case",
    "sampler": "test_every_sampler_proposes_reproducible_candidates_inside_the_space",
    "config kind": "test_every_config_kind_is_told_by_its_marks_loads_and_names_its_check_and_driver",
}


@pytest.mark.parametrize("name", list(RATE_ESTIMATORS))
def test_every_rate_estimator_is_stable_and_recovers_a_constant_rate(name):
    """Each estimator's example, validated by its model and built at T = 10 ms for 0.01° of angle
    noise: its state matrix is stable; in the controller's kernel its first tick returns the
    assumed rate, a still joint reads 0 and a joint turning at 0.3 rad/s reads 0.3 rad/s once the
    start has died out (the angles' own slope). A model-based one (its estimate made in the loop)
    instead runs 2 s of the paper suite on the parallel robot, within 0.02 rad/s RMS of the
    simulator's true rate after the first second."""
    entry = RATE_ESTIMATORS[name]
    config = validate_rate(entry.example)
    rate = rate_filter(config, 0.01, np.radians(0.01))
    assert max(abs(np.linalg.eigvals(rate.a))) < 1
    if entry.model_based:
        experiment = load_experiment(
            configs_dir() / "paper_handtuned.yaml", ["sim.duration=2", "robots=[parallel]", f"sensor.rate={entry.example}"]
        )
        for result in run_suite(experiment, progress=False):
            after = result.trace.t >= 1.0
            error = result.trace.controller["qd_est"][after] - result.trace.qd[after]
            assert np.sqrt(np.mean(error**2)) < 0.02, result.controller
        return
    for slope in (0.0, 0.3):
        controller = TrackingController(PD(0.0, 0.0), sine(0.0, 0.05, 1), 0.01, rate)
        controller.reset(np.array([0.2]))
        estimates = []
        for k in range(600):
            controller.step(0.01 * k, np.array([0.2 + slope * 0.01 * k]))
            estimates.append(controller.last["qd_est"][0, 0])
        assert estimates[0] == 0.0  # the reference's rate at reset (amplitude 0)
        assert estimates[-1] == pytest.approx(slope, abs=1e-9)


def test_every_registry_is_one_registry_type_with_its_contract_test():
    """Every extension point is a mrrsim.registry.Registry (so: duplicate names refused, unknown
    names answered with the listing), and each has a contract test over all its entries."""
    import mrrsim.cli  # noqa: F401  (imports every layer, so every registry is made)
    from mrrsim.registry import REGISTRIES, Registry

    assert set(REGISTRIES) == set(CONTRACTS)
    import mrrsim.registry

    unnamed = [what for what in REGISTRIES if what not in " ".join(mrrsim.registry.__doc__.split())]
    assert not unnamed, f"mrrsim/registry.py's docstring does not name the registries {unnamed}"
    sources = "\n".join(p.read_text() for p in Path(__file__).resolve().parent.rglob("test_*.py"))
    for what, test in CONTRACTS.items():
        assert f"def {test}(" in sources, f"the {what} registry's contract test {test} is missing"
    demo = Registry("demo entry")
    try:
        demo.register("a", 1)
        demo.register("a", 1)  # the same entry again: a module imported twice
        with pytest.raises(ValueError, match="demo entry 'a' is registered already"):
            demo.register("a", 2)
        with pytest.raises(ValueError, match=r"unknown demo entry 'b'; registered: a"):
            demo.resolve("b")
    finally:
        REGISTRIES.pop("demo entry")
