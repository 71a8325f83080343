"""Compare the closed loop's cost on two source trees: one probe run on each in turn, interleaved,
so that both see the same machine load.

    git worktree add /tmp/old <commit>
    python scripts/bench_versions.py --old /tmp/old --new . --repeats 7

Each repeat runs :data:`PROBE` once per tree (old first, then new, alternating the order every
repeat) in a fresh process with that tree first on PYTHONPATH. The probe uses only what both
trees have (``load_experiment``, ``run_suite``, ``robot_model``, ``control_law``,
``TrackingController``) and times, medians of ``--inner``: the hand-tuned paper suite
(configs/paper_handtuned.yaml; in a tree from before it, its paper.yaml), the physics floor (the
same models in one mujoco.batch.Batch, no controller), their ratio, and one controller tick for
two joints of PD, T1 fixed, IT2 fixed, IT2 varying, IT2 fixed on exact KM, IT2 varying with the
σ-modification and with the compensator u_e (each branch of the fuzzy tick). Prints the per-tree
medians, and the median and the range of the paired new/old ratios.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

PROBE = """
import json, statistics, sys, time
from mujoco.batch import Batch
from mrrsim.config import load_experiment
from mrrsim.control import TrackingController
from mrrsim.experiment import run_suite
from mrrsim.experiment.build import control_law, reference, robot_model
from mrrsim.resources import configs_dir

duration, inner, ticks = float(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
suite = configs_dir() / "paper_handtuned.yaml"
if not suite.exists():  # a tree from before issue 52, whose paper.yaml was the hand-tuned suite
    suite = configs_dir() / "paper.yaml"
config = load_experiment(suite, [f"sim.duration={duration}"])
settings, n = config.sim, len(config.controllers)
models = [robot_model(r) for r in config.robots]

def timed(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start

def floor():
    batch = Batch(models[0], len(models) * n, nthread=settings.threads, persistent=True)
    batch.set_models([m for m in models for _ in range(n)])
    for _ in range(settings.n_ticks):
        batch.step(nstep=settings.substeps)

run_suite(config, progress=False)  # the kernels compiled or loaded, the models cached
out = {"suite": [], "floor": [], "suite/floor": []}
for _ in range(inner):
    s, f = timed(lambda: run_suite(config, progress=False)), timed(floor)
    out["suite"].append(s), out["floor"].append(f), out["suite/floor"].append(s / f)
ref = reference(config.reference, 2)
q = ref(0.0)[0] + 0.01
# the branches of the fuzzy tick: T1 fixed, exact KM (type reduction), a robust modification of
# the adaptation, the compensator u_e; beside the paper's PD, IT2 fixed and IT2 varying
EXTRA = [
    {"name": "KM fixed", "type": "fuzzy_fixed", "sets": "it2", "engine": "km"},
    {"name": "IT2 varying, sigma", "type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9],
     "robust": {"kind": "sigma", "sigma": 0.5}},
    {"name": "IT2 varying, u_e", "type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9], "compensator": {}},
]
extra = load_experiment(suite, [f"controllers={[{'name': 'PD', 'type': 'pd'}] + EXTRA}"])
for name in ("PD", "T1 fixed", "IT2 fixed", "IT2 varying", *(e["name"] for e in EXTRA)):
    cfg = next(c for c in [*config.controllers, *extra.controllers] if c.name == name)
    controller = TrackingController(control_law(cfg, config, 2), ref, settings.control_period)
    def steps():
        controller.reset(q)
        for k in range(ticks):
            controller.step(k * settings.control_period, q)
    steps()
    out[f"tick {name} (us)"] = [timed(steps) / ticks * 1e6 for _ in range(inner)]
print(json.dumps({k: statistics.median(v) for k, v in out.items()}))
"""


def own_data(tree: Path) -> None:
    """Make ``tree``'s sources find their own configs and models. ``mrrsim.resources`` asks for
    the packages ``mrrsim.configs`` and ``mrrsim.models``, which an editable install of another
    checkout maps to that checkout's folders; links inside the tree's ``mrrsim/`` come first on
    PYTHONPATH, so each tree runs its own hand-tuned suite."""
    for name in ("configs", "models"):
        link = tree.resolve() / "mrrsim" / name
        if not link.exists():
            link.symlink_to(Path("..") / name)


def measure(tree: Path, duration: float, inner: int, ticks: int) -> dict[str, float]:
    """The probe's medians on ``tree``'s sources."""
    own_data(tree)
    env = {**os.environ, "PYTHONPATH": f"{tree.resolve()}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    cmd = [sys.executable, "-c", PROBE, str(duration), str(inner), str(ticks)]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, cwd=tree)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", type=Path, required=True, help="source tree of the old code")
    parser.add_argument("--new", type=Path, default=Path("."), help="source tree of the new code")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--inner", type=int, default=3, help="repeats inside each probe (its median)")
    parser.add_argument("--ticks", type=int, default=3000, help="controller ticks per latency measurement")
    args = parser.parse_args()
    rows: dict[str, list[dict[str, float]]] = {"old": [], "new": []}
    for k in range(args.repeats):
        order = ("old", "new") if k % 2 == 0 else ("new", "old")
        for name in order:
            rows[name].append(measure(getattr(args, name), args.duration, args.inner, args.ticks))
        print(
            f"repeat {k + 1}: " + ", ".join(f"{n} {rows[n][-1]['suite/floor']:.3f}" for n in ("old", "new")), flush=True
        )
    keys = list(rows["old"][0])
    print("\n| what | old | new | median of new/old pairs | their range |\n| --- | ---: | ---: | ---: | ---: |")
    for key in keys:
        old, new = (statistics.median(r[key] for r in rows[n]) for n in ("old", "new"))
        pairs = [n[key] / o[key] for n, o in zip(rows["new"], rows["old"])]
        print(f"| {key} | {old:.3f} | {new:.3f} | {statistics.median(pairs):.3f} | {min(pairs):.3f}–{max(pairs):.3f} |")
    print(f"\n{args.repeats} interleaved repeats; target: suite/floor and ticks, new/old ≤ 1.03")


if __name__ == "__main__":
    main()
