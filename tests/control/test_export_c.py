"""The C export (mrrsim export-c) against the simulated controller: compiled with the system's C
compiler, fed the recorded encoder angles of a noisy closed-loop run, its commands equal the
recorded ones tick by tick for every registered controller type and every engine, adaptive law,
robust modification and the compensator; run in the loop through ctypes, it gives the run's
MSEs; and it cross-compiles for a Cortex-M4."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from mrrsim.config import load_experiment
from mrrsim.control import CONTROLLERS, TrackingController, controller_type, sine
from mrrsim.control import kernels as ck
from mrrsim.control.model_terms import needs_of
from mrrsim.control.export_c import ExportError, c_sources, write_inputs
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import controller_row
from mrrsim.experiment.c_export import export_c, exported_controller
from mrrsim.resources import configs_dir
from law_entries import ROBUST, VARYING, fixed_entries
from required_tools import tool


def cc() -> str:
    return tool("cc", "gcc", "the C export's host build")


RULES_FILE = Path(__file__).parents[2] / "examples" / "fuzzy" / "controller_it2.fis"
#: The paper config, 2 s, 0.05° encoder noise, a low-pass rate filter (the observer is the simulator's).
OVERRIDES = ["sim.duration=2", "sensor.noise_std_deg=0.05", "sensor.rate={kind: lowpass, cutoff_hz: 10.0}"]


def _entries() -> list[dict]:
    """Every engine fixed; the adaptive laws, each robust modification, shared Θ, a full F, the
    compensator, a rules_file base; every model-free type mrrsim registers, by its own example (a
    type a plugin registers, as other tests do, is a user's: it may be a Python law without C; a
    model-based one is refused, :func:`test_a_model_based_law_is_refused_by_name`)."""
    fixed, varying, robust = fixed_entries(with_t1=True), VARYING, ROBUST
    entries = fixed + [varying, {**varying, "sets": "t1"}, {**varying, "law": "algebraic"}]
    entries += [{**varying, "robust": r} for r in robust] + [{**varying, "robust": robust, "shared_theta": True}]
    entries += [
        {**varying, "tuning": {"adaptation_gain": np.linspace(5, 20, 18).tolist()}},
        {**varying, "compensator": {"robust": [robust[1], robust[2]]}},
        {"type": "fuzzy_fixed", "sets": "it2", "engine": "km", "compensator": {}},
        {"type": "fuzzy_fixed", "sets": "it2", "rules_file": str(RULES_FILE)},
        {**varying, "engine": "tsk5", "rules_file": str(RULES_FILE)},
    ]
    shipped = [
        kind for kind in CONTROLLERS.values() if kind.build.__module__.startswith("mrrsim.")
    ]  # not a test's plugin
    examples = [kind.config.model_validate(kind.config.example) for kind in shipped]
    entries += [example.model_dump(exclude={"name"}, exclude_defaults=True) | {"type": example.type}
                for example in examples if not needs_of(example)]  # fmt: skip
    return [{"name": f"c{i}", **entry} for i, entry in enumerate(entries)]


def model_based() -> list[dict]:
    """Every model-based type mrrsim registers, by its own example, never none."""
    kinds = [kind for kind in CONTROLLERS.values() if kind.build.__module__.startswith("mrrsim.")]
    entries = [kind.config.example for kind in kinds if needs_of(kind.config.model_validate(kind.config.example))]
    assert len(entries) >= 3
    return entries


def make() -> str:
    return tool("make", "make", "the export's Makefile")


def named(**content) -> list[str]:
    """The names of the entries whose keys hold exactly ``content`` (the others at their defaults:
    no law, engine, robust modification, tuning, compensator or rules file), never none: selected by
    what they are, not by their position, which a plugin's engine would shift."""
    optional = ("law", "engine", "engine_params", "robust", "tuning", "compensator", "rules_file", "shared_theta")
    names = [
        entry["name"]
        for entry in _entries()
        if all(entry.get(k) == v for k, v in content.items())
        and not any(entry.get(k) not in (None, {}) for k in optional if k not in content)
    ]
    assert names, f"no controller entry is {content}"
    return names


def _config():
    entries = _entries()
    return load_experiment(
        configs_dir() / "paper_handtuned.yaml", OVERRIDES + [f"controllers={[{'name': 'PD', 'type': 'pd'}] + entries}"]
    )


@pytest.fixture(scope="module")
def recorded():
    """The config, and the closed-loop runs of every entry on both robots (the baseline PD first),
    once the C compiler they are compiled with is known to be there."""
    cc()
    config = _config()
    return config, run_suite(config, progress=False)


def _harness(directory: Path, files: dict[str, str], flags: tuple[str, ...] = ()) -> Path:
    for name, text in files.items():
        (directory / name).write_text(text)
    command = [
        cc(),
        "-std=c99",
        "-O2",
        "-Wall",
        "-Wextra",
        "-Werror",
        *flags,
        "-o",
        "harness",
        "harness.c",
        "controller.c",
        "-lm",
    ]
    subprocess.run(command, cwd=directory, check=True, capture_output=True)
    return directory / "harness"


def _outputs(harness: Path, t: np.ndarray, q: np.ndarray) -> dict[str, np.ndarray]:
    """The C controller's outputs at each recorded tick, from its harness: the command before
    saturation and the law's parts u_pd, u_fuzzy, u_e (T, J) and Θ (T, J, 2M)."""
    inputs = write_inputs(t, q, harness.parent / "inputs.csv")
    out = subprocess.run([str(harness)], stdin=inputs.open(), capture_output=True, text=True, check=True).stdout
    columns = np.loadtxt(out.splitlines(), delimiter=",", ndmin=2)
    j = q.shape[1]
    block = lambda k: columns[:, 1 + k * j : 1 + (k + 1) * j]  # noqa: E731
    theta = columns[:, 1 + 5 * j :]
    return {"command": block(1), "u_pd": block(2), "u_fuzzy": block(3), "u_e": block(4),
            "theta": theta.reshape(len(t), j, -1)}  # fmt: skip


def _commands(harness: Path, t: np.ndarray, q: np.ndarray) -> np.ndarray:
    return _outputs(harness, t, q)["command"]


def test_every_controller_s_c_export_computes_the_recorded_commands_tick_by_tick(recorded, tmp_path):
    """200 ticks of each run (noisy angles, so every branch of the adaptation and the dead zones is
    exercised): the command and each part the run recorded (u_pd, u_fuzzy, u_e, Θ) within 1e-12 of
    that part's scale. The C performs the kernels'
    operations in their order over the same workspace, so the two agree to rounding; a dead zone or
    projection that switches at a tick where the two differ would show as a divergence from that
    tick on, and the failure names the tick."""
    config, results = recorded
    for k, result in enumerate(results):
        controller, limits = exported_controller(config, result.controller, result.robot)
        directory = tmp_path / f"run{k}"
        directory.mkdir()
        harness = _harness(directory, c_sources(controller, limits, f"{result.controller} on {result.robot}"))
        trace = result.trace
        outputs = _outputs(harness, trace.t, trace.q_meas)
        recorded = {
            "command": trace.tau_cmd,
            **{k: trace.controller[k] for k in ("u_pd", "u_fuzzy", "u_e", "theta") if k in trace.controller},
        }
        if "theta" in recorded:  # beside a wider law the record pads Θ with NaN: this law's 2M lead
            recorded["theta"] = recorded["theta"][..., : outputs["theta"].shape[-1]]
        for part, value in recorded.items():
            if np.all(np.isnan(value)):  # a part of another row's law in this run's stack (u_e, Θ)
                continue
            assert np.all(np.isfinite(value)), (result.controller, part)
            ours = outputs[part].reshape(value.shape)
            scale = np.abs(value).max()
            wrong = np.flatnonzero(np.any((np.abs(ours - value) > 1e-12 * scale).reshape(len(value), -1), axis=1))
            assert wrong.size == 0, f"{result.controller} on {result.robot}: {part} first differs at tick {wrong[0]}"


@pytest.mark.parametrize("entry", model_based(), ids=lambda entry: entry["type"])
def test_a_model_based_law_is_refused_by_name(entry):
    """A controller whose law needs the robot's model terms (which the C export does not carry) is
    refused in one line naming it, its type and the terms; its law handed to c_sources directly, by
    the law's name; the model-free types export (the test above)."""
    overrides = OVERRIDES + [f"controllers={[entry]}", f"baseline={entry['name']}"]
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", overrides)
    line = rf"controller '{re.escape(entry['name'])}' \({entry['type']}\) needs the robot's model \(.*\), which the C export"
    with pytest.raises(ExportError, match=line):
        exported_controller(config, entry["name"], "parallel")
    cfg = config.controllers[0]
    law = controller_type(cfg.type).build([controller_row(config, cfg, 2)], 2)
    controller = TrackingController(law, sine(1.0, 0.05, 2), 0.005)
    controller.reset(np.zeros(2))
    name = "pd_model" if entry["type"].startswith("pd_") else entry["type"]
    with pytest.raises(ExportError, match=rf"the {name} law needs the robot's model \(.*\), which the C export"):
        c_sources(controller, [80.0, 80.0], "x")


QDD_HARNESS = """#include <stdio.h>
#include "controller.h"
int main(void) {{
    mrrsim_controller c; mrrsim_real q[MRRSIM_JOINTS] = {{0}}, tau[MRRSIM_JOINTS]; double t;
    mrrsim_init(&c);
    while (scanf(" %lf", &t) == 1) {{
        mrrsim_step(&c, (mrrsim_real)t, q, tau);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf("%s%.17g", j ? "," : "", (double)c.tracking[c.tracking_layout[{at}] + j]);
        printf("\\n");
    }}
    return 0;
}}
"""


@pytest.mark.parametrize(
    "reference, closed",
    [
        ("{kind: multisine, components: [{amplitude_deg: 30, frequency_hz: 0.5, phase_deg: 10}, "
         "{amplitude_deg: 5, frequency_hz: 2.0}]}",
         lambda t: -np.radians(30) * np.pi**2 * np.sin(np.pi * t + np.radians(10))
         - np.radians(5) * (4 * np.pi) ** 2 * np.sin(4 * np.pi * t)),
        ("{kind: point_to_point, start_deg: 0, goal_deg: 30, move_duration: 1.5, start_time: 0.2}",
         lambda t: np.radians(30) * 60 * (s := np.clip((t - 0.2) / 1.5, 0, 1)) * (1 - s) * (1 - 2 * s) / 1.5**2),
    ],
    ids=["multi-sine", "minimum jerk"],
)  # fmt: skip
def test_the_c_reference_gives_the_acceleration_s_closed_form(reference, closed, tmp_path):
    """The C export's reference code writes q̈_d beside q_d and q̇_d (the MultiSine in the kernels,
    the minimum-jerk move in its own function): read from the exported controller's floats after each
    tick, it is the closed form (written here by hand) within 1e-12 rad/s² on both joints."""
    cc()
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", OVERRIDES + [f"reference={reference}"])
    files = c_sources(*exported_controller(config, "PD", "parallel"), "q̈_d")
    files["harness.c"] = QDD_HARNESS.format(at=ck.QDD_D)
    harness = _harness(tmp_path, files)
    t = np.linspace(0.0, 2.0, 81)
    times = "\n".join(repr(float(x)) for x in t)
    out = subprocess.run([str(harness)], input=times, capture_output=True, text=True, check=True)
    got = np.loadtxt(out.stdout.splitlines(), delimiter=",")
    np.testing.assert_allclose(got, np.stack([closed(t)] * 2, axis=1), rtol=1e-12, atol=1e-12)
    assert np.abs(got).max() > 1.0


def test_a_law_without_a_c_export_is_refused_by_name():
    """A user's NumPy law has no kernel, so no C; the simulator's model-based observer neither."""
    custom = load_experiment(
        configs_dir() / "paper_handtuned.yaml",
        OVERRIDES
        + [
            "controllers=[{name: PD, type: pd}, {name: mine, type: custom, path: 'custom_laws:Scaled', params: {gain: 2.0}}]"
        ],
    )
    with pytest.raises(ExportError, match="the law Scaled has no C export"):
        c_sources(*exported_controller(custom, "mine", "parallel"), "x")
    with pytest.raises(ExportError, match="model-based observer"):
        exported_controller(load_experiment(configs_dir() / "paper_handtuned.yaml"), "PD", "parallel")


@pytest.mark.parametrize("name", ["IT2 varying", "T1 fixed", "PD"])
def test_the_c_controller_in_the_loop_gives_the_run_s_mses(name, tmp_path):
    """The paper's controller exported for each robot, built as a shared library and run in the
    closed loop through ctypes (mrrsim.control.c_law.ExportedC, a custom law) in place of the
    compiled one: every joint's MSE equals mrrsim run's to the golden regression's floor (1e-4
    relative), on 5 s of the paper suite with its encoder noise."""
    compiler = cc()
    overrides = OVERRIDES[1:] + ["sim.duration=5"]
    for robot in ("parallel", "perpendicular"):
        config = load_experiment(configs_dir() / "paper_handtuned.yaml", overrides + [f"robots=[{robot}]", "baseline=PD"])
        entry = next(c for c in config.controllers if c.name == name).model_dump(
            mode="json", by_alias=True, exclude_none=True
        )
        entry["name"] = "under test"
        directory = tmp_path / robot
        export_c(config, "paper_handtuned.yaml", name, robot, directory)
        library_build = [compiler, "-std=c99", "-O2", "-fPIC", "-shared", "-o", "libcontroller.so", "controller.c", "-lm"]
        subprocess.run(library_build, cwd=directory, check=True, capture_output=True)  # the Makefile's rule
        library = {"name": "under test", "type": "custom", "path": "mrrsim.control.c_law:ExportedC",
                   "params": {"library": str(directory / "libcontroller.so")}}  # fmt: skip
        runs = {}
        for label, controller in (("compiled", entry), ("c", library)):
            with_it = load_experiment(
                configs_dir() / "paper_handtuned.yaml",
                overrides
                + [f"robots=[{robot}]", f"controllers={[{'name': 'PD', 'type': 'pd'}, controller]}", "baseline=PD"],
            )
            runs[label] = next(r for r in run_suite(with_it, progress=False) if r.controller == "under test")
        np.testing.assert_allclose(runs["c"].metrics.mse_deg2, runs["compiled"].metrics.mse_deg2, rtol=1e-4, atol=0)


def test_the_float_build_follows_the_double_one(recorded, tmp_path):
    """precision='float': the same controller in single precision, on the recorded inputs of every
    run of the IT2 and T1 varying controllers and the IT2 fixed one on TSK5: its commands stay within
    1e-3 of each run's torque scale of the double build's (scripts/bench_export_c.py reports the
    error on the paper suite)."""
    config, results = recorded
    chosen = named(**VARYING) + named(**{**VARYING, "sets": "t1"}) + named(type="fuzzy_fixed", sets="it2", engine="tsk5")
    runs = [r for r in results if r.controller in chosen]
    assert len(runs) == 2 * len(chosen) == 6
    for result in runs:
        controller, limits = exported_controller(config, result.controller, result.robot)
        commands = {}
        for precision in ("double", "float"):
            directory = tmp_path / f"{result.controller}-{result.robot}-{precision}"
            directory.mkdir()
            harness = _harness(directory, c_sources(controller, limits, "x", precision))
            commands[precision] = _commands(harness, result.trace.t, result.trace.q_meas)
        scale = np.abs(commands["double"]).max()
        error = np.abs(commands["float"] - commands["double"]).max()
        assert 0 < error < 1e-3 * scale, (result.controller, result.robot, error / scale)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_the_export_cross_compiles_for_a_cortex_m4(tmp_path, precision):
    """Debian's gcc-arm-none-eabi, -mcpu=cortex-m4 -mfloat-abi=hard -ffreestanding -std=c99 -Wall
    -Wextra -Werror, for the IT2 varying controller with the robust compensator (the largest law)."""
    arm = tool("arm-none-eabi-gcc", "gcc-arm-none-eabi", "the Cortex-M4 cross-compile")
    (largest,) = named(**VARYING, compensator={"robust": [ROBUST[1], ROBUST[2]]})
    files = c_sources(*exported_controller(_config(), largest, "parallel"), "cortex-m4", precision)
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    flags = ["-mcpu=cortex-m4", "-mfloat-abi=hard", "-ffreestanding", "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2"]
    subprocess.run(
        [arm, *flags, "-c", "controller.c", "-o", "controller.o"], cwd=tmp_path, check=True, capture_output=True
    )
    sizes = subprocess.run(
        [arm.replace("gcc", "size"), "controller.o"], cwd=tmp_path, check=True, capture_output=True, text=True
    )
    text, data, bss = (int(v) for v in sizes.stdout.splitlines()[1].split()[:3])
    assert text > 1000 and data + bss == 0  # the parameters are constants; the state is the caller's


def test_export_c_from_the_command_line_with_a_run_s_recording(tmp_path, mrrsim_cli):
    """mrrsim run records a run (Parquet); mrrsim export-c --inputs turns its encoder angles into the
    harness's inputs.csv; the Makefile's harness, fed them, gives the recorded applied torques (no
    delay: the command saturated at the torque limits)."""
    compiler, make_path = cc(), make()
    overrides = ["--set", "sim.duration=1", "--set", "sensor.rate={kind: lowpass, cutoff_hz: 10.0}"]
    overrides += ["--set", "robots=[parallel]", "--set", "record.sinks=[parquet]", "--controllers", "IT2 varying"]
    run = mrrsim_cli(
        "run",
        str(configs_dir() / "paper_handtuned.yaml"),
        *overrides,
        "--logs",
        str(tmp_path / "logs"),
        "--quiet",
        "--no-figures",
    )
    assert run.returncode == 0, run.stderr
    (recording,) = (tmp_path / "logs").rglob("parallel__it2_varying.parquet")
    out = tmp_path / "c"
    export = mrrsim_cli(
        "export-c", str(configs_dir() / "paper_handtuned.yaml"), "--controller", "IT2 varying", "--robot", "parallel",
        "--out", str(out), "--inputs", str(recording), *overrides[:4],
    )  # fmt: skip
    assert export.returncode == 0, export.stderr
    subprocess.run([make_path, "-s", "-C", str(out), "harness", f"CC={compiler}"], check=True, capture_output=True)
    result = subprocess.run([str(out / "harness")], stdin=(out / "inputs.csv").open(), capture_output=True, text=True)
    tau = np.loadtxt(result.stdout.splitlines(), delimiter=",", ndmin=2)[:, 1:3]
    import pyarrow.parquet as pq

    table = pq.read_table(recording)
    recorded = np.column_stack([table.column(f"control.tau.joint{j}").to_numpy() for j in (1, 2)])
    np.testing.assert_allclose(tau, recorded, rtol=0, atol=1e-12 * np.abs(recorded).max())


def test_a_point_to_point_reference_runs_in_the_c_controller(tmp_path):
    """The minimum-jerk reference, which the Runner computes in NumPy and the C computes itself: the
    commands of a noisy closed-loop move equal the recorded ones within 1e-12 of their scale."""
    cc()
    move = "reference={kind: point_to_point, start_deg: 0, goal_deg: [30, -20], move_duration: 1.0, start_time: 0.3}"
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", OVERRIDES + [move])
    for k, result in enumerate(r for r in run_suite(config, progress=False) if r.robot == "parallel"):
        directory = tmp_path / f"run{k}"
        directory.mkdir()
        harness = _harness(directory, c_sources(*exported_controller(config, result.controller, "parallel"), "move"))
        command = _commands(harness, result.trace.t, result.trace.q_meas)
        np.testing.assert_allclose(
            command, result.trace.tau_cmd, rtol=0, atol=1e-12 * np.abs(result.trace.tau_cmd).max()
        )
