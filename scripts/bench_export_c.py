"""Benchmark the C export: time per tick, code size, and what float precision costs on the paper suite.

    python scripts/bench_export_c.py [--repeats 7] [--duration 20]

For each of the paper's controllers (and a KM controller with the compensator, the largest law),
exported for the parallel robot (the paper config with a 10 Hz low-pass rate filter: its observer
is the simulator's):

1. the C ``mrrsim_step``'s median time per tick on this machine (``cc -O2``; a loop over the ticks
   of a recorded run, timed with clock_gettime, median over repeats), beside the compiled path's
   ``TrackingController.step`` (numba, called from Python) on the same ticks, and their ratio;
2. text + rodata size (``size``) of ``controller.o``: host (``cc -O2``) and Cortex-M4
   (``arm-none-eabi-gcc -mcpu=cortex-m4 -mfloat-abi=hard -O2``), double and float;
3. float against double on the paper suite (both robots, ``--duration`` s, encoder noise as
   configured): the largest torque difference on the recorded inputs, relative to the run's torque
   scale, and each joint's MSE in the closed loop with the float controller through ctypes against
   the double one's.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from _timing import machine, median_time

from mrrsim.config import load_experiment
from mrrsim.control.export_c import c_sources, write_inputs
from mrrsim.experiment import run_suite
from mrrsim.experiment.c_export import exported_controller
from mrrsim.resources import configs_dir

RATE = "sensor.rate={kind: lowpass, cutoff_hz: 10.0}"
EXTRA = {"name": "IT2 KM + u_e", "type": "fuzzy_fixed", "sets": "it2", "engine": "km", "compensator": {}}
BENCH = r"""#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
#include "controller.h"
#include "inputs.h"
int main(void) {
    mrrsim_controller c;
    mrrsim_real tau[MRRSIM_JOINTS];
    double best = 1e30;
    for (int repeat = 0; repeat < REPEATS; repeat++) {
        struct timespec start, stop;
        mrrsim_init(&c);
        clock_gettime(CLOCK_MONOTONIC, &start);
        for (int k = 0; k < TICKS; k++) mrrsim_step(&c, (mrrsim_real)(k * MRRSIM_PERIOD), Q[k], tau);
        clock_gettime(CLOCK_MONOTONIC, &stop);
        double per_tick = ((stop.tv_sec - start.tv_sec) + 1e-9 * (stop.tv_nsec - start.tv_nsec)) / TICKS;
        printf("%.9g\n", per_tick);
        if (per_tick < best) best = per_tick;
    }
    return best < 0;
}
"""


def _build(directory: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (directory / name).write_text(text)


def _size(compiler: str, directory: Path, flags: list[str]) -> int:
    subprocess.run([compiler, *flags, "-c", "controller.c", "-o", "size.o"], cwd=directory, check=True)
    size = compiler.replace("gcc", "size") if "arm" in compiler else "size"
    text = subprocess.run([size, "size.o"], cwd=directory, check=True, capture_output=True, text=True).stdout
    return int(text.splitlines()[1].split()[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--duration", type=float, default=20.0)
    args = parser.parse_args()
    arm = shutil.which("arm-none-eabi-gcc")
    paper = load_experiment(configs_dir() / "paper_handtuned.yaml", [RATE, f"sim.duration={args.duration}"])
    entries = [c.model_dump(mode="json", by_alias=True, exclude_none=True) for c in paper.controllers] + [EXTRA]
    config = load_experiment(
        configs_dir() / "paper_handtuned.yaml", [RATE, f"sim.duration={args.duration}", f"controllers={entries}"]
    )
    results = run_suite(config, progress=False)
    work = Path(tempfile.mkdtemp())
    print(f"{machine()}; cc and arm-none-eabi-gcc -O2; medians of {args.repeats}\n")
    print(
        f"{'controller':<14} {'C step (µs)':>12} {'compiled step (µs)':>19} {'ratio':>6} "
        f"{'host text (B)':>14} {'M4 double (B)':>14} {'M4 float (B)':>13}"
    )
    for entry in entries:
        name = entry["name"]
        result = next(r for r in results if r.controller == name and r.robot == "parallel")
        controller, limits = exported_controller(config, name, "parallel")
        directory = work / name.replace(" ", "_").replace("+", "")
        directory.mkdir()
        _build(directory, c_sources(controller, limits, name))
        q = result.trace.q_meas
        rows = ",\n".join("{" + ",".join(repr(float(v)) for v in qk) + "}" for qk in q)
        (directory / "inputs.h").write_text(
            f"#define TICKS {len(q)}\n#define REPEATS {args.repeats}\nstatic const mrrsim_real Q[TICKS][MRRSIM_JOINTS] = {{{rows}}};\n"
        )
        (directory / "bench.c").write_text(BENCH)
        subprocess.run(
            ["cc", "-std=c99", "-O2", "-o", "bench", "bench.c", "controller.c", "-lm"], cwd=directory, check=True
        )
        times = [
            float(v) for v in subprocess.run(["./bench"], cwd=directory, capture_output=True, text=True).stdout.split()
        ]
        c_tick = float(np.median(times))
        fresh, _ = exported_controller(config, name, "parallel")
        t = result.trace.t

        def compiled():
            fresh.reset(np.zeros(q.shape[1]))
            for tk, qk in zip(t, q):
                fresh.step(tk, qk)

        py_tick = median_time(compiled, args.repeats) / len(q)
        host = _size("cc", directory, ["-std=c99", "-O2"])
        m4 = ["-mcpu=cortex-m4", "-mfloat-abi=hard", "-ffreestanding", "-std=c99", "-O2"]
        sizes = ["–", "–"]
        if arm:
            sizes[0] = str(_size(arm, directory, m4))
            _build(directory, c_sources(controller, limits, name, "float"))
            sizes[1] = str(_size(arm, directory, m4))
        print(
            f"{name:<14} {c_tick * 1e6:>12.2f} {py_tick * 1e6:>19.2f} {py_tick / c_tick:>6.1f} {host:>14} "
            f"{sizes[0]:>14} {sizes[1]:>13}"
        )
    _float_cost(config, entries, results, work)


def _commands(directory: Path, t: np.ndarray, q: np.ndarray) -> np.ndarray:
    subprocess.run(
        ["cc", "-std=c99", "-O2", "-o", "harness", "harness.c", "controller.c", "-lm"], cwd=directory, check=True
    )
    inputs = write_inputs(t, q, directory / "inputs.csv")
    out = subprocess.run(
        ["./harness"], cwd=directory, stdin=inputs.open(), capture_output=True, text=True, check=True
    ).stdout
    return np.loadtxt(out.splitlines(), delimiter=",", ndmin=2)[:, 1 + q.shape[1] :]


def _float_cost(config, entries, results, work: Path) -> None:
    """Float against double: torque on the recorded inputs, and the closed loop's MSEs through ctypes."""
    print("\nfloat against double on the paper suite (max |Δτ| / the run's max |τ|; MSE, deg², per joint)")
    print(f"{'robot':<14} {'controller':<14} {'max |Δτ| rel':>13} {'MSE double':>24} {'MSE float':>24}")
    for result in (r for r in results if r.controller != "PD"):
        controller, limits = exported_controller(config, result.controller, result.robot)
        commands, mse = {}, {}
        for precision in ("double", "float"):
            directory = work / f"{result.robot}-{result.controller}-{precision}".replace(" ", "_").replace("+", "")
            directory.mkdir()
            _build(directory, c_sources(controller, limits, result.controller, precision))
            commands[precision] = _commands(directory, result.trace.t, result.trace.q_meas)
            subprocess.run(
                ["cc", "-std=c99", "-O2", "-fPIC", "-shared", "-o", "lib.so", "controller.c", "-lm"],
                cwd=directory,
                check=True,
            )
            entry = {
                "name": "C",
                "type": "custom",
                "path": "mrrsim.control.c_law:ExportedC",
                "params": {"library": str(directory / "lib.so")},
            }
            loop = load_experiment(
                configs_dir() / "paper_handtuned.yaml",
                [
                    RATE,
                    f"sim.duration={config.sim.duration}",
                    f"robots=[{result.robot}]",
                    f"controllers={[entries[0], entry]}",
                ],
            )
            mse[precision] = next(r for r in run_suite(loop, progress=False) if r.controller == "C").metrics.mse_deg2
        error = np.abs(commands["float"] - commands["double"]).max() / np.abs(commands["double"]).max()
        fmt = lambda a: "[" + ", ".join(f"{v:.6g}" for v in a) + "]"  # noqa: E731
        print(
            f"{result.robot:<14} {result.controller:<14} {error:>13.2e} {fmt(mse['double']):>24} {fmt(mse['float']):>24}"
        )


if __name__ == "__main__":
    main()
