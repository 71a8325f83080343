"""Bad input across the newer commands: mutants of valid inputs fed to mrrsim's CLI, each of which
must end with exit 0, or a non-zero exit with one message on stderr: no traceback, no hang.

python scripts/fuzz_inputs.py [--mutants 100] [--seed 0] [--timeout 30] [--only identify,fis,...]

Targets, each from a valid seed (written into a scratch folder):

- ``identify``: the identify YAML and its CSV log (2 parameters, 40 samples: a fit of a second);
- ``calibrate``: a calibration YAML through ``mrrsim validate``;
- ``export-c``: an experiment YAML and the command's arguments;
- ``export-fis``: an experiment YAML and the controller's name;
- ``fis``: ``.fis`` text (examples/fuzzy/controller_it2.fis) and FML text
  (tests/data/fuzzy/tipper_tsk.xml), with ``--at`` inputs;
- ``tune``: a tuning YAML, its budget held at 3 evaluations of a 0.2 s experiment (a mutant may
  change anything else).

A YAML mutant (one to three mutations) deletes a key, puts a value of another kind in its place (a
string, a negative, a huge number, NaN, a list, a mapping, null, a boolean), misspells a key, or
duplicates a list entry; a text mutant deletes, duplicates or truncates a line, or puts garbage,
NaN or a huge number in place of a number. Each mutant runs ``mrrsim.cli.main`` in this process (no
interpreter start per mutant) under an alarm of ``--timeout`` s. A refusal is judged by
:func:`refusal_problem`: one ``mrrsim COMMAND: …`` line, which a config error with several wrong
keys continues with one line per key (each naming its file and key), and never a traceback. Prints
the counts per target and every offending mutant; exits 1 if there is one.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import dataclasses
import io
import random
import re
import shutil
import signal
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any, Callable

import yaml

ROOT = Path(__file__).resolve().parents[1]

#: Values of another kind put in a key's place.
ODD_VALUES = ["", "abc", -1, -1e9, 1e300, float("nan"), 0, [], [1, "x"], {}, {"a": 1}, None, True, "1e999"]

EXPERIMENT = {
    "name": "fuzz",
    "robots": ["parallel"],
    "sim": {"duration": 0.2},
    "sensor": {"rate": {"kind": "lowpass", "cutoff_hz": 10.0}},
    "reference": {"kind": "sine", "amplitude_deg": 20.0, "frequency_hz": 0.5},
    "tuning": {"kp": 150.0, "kd": 15.0, "m": 0.45, "n": 0.55, "fuzzy_gain": 10.0, "e_range_deg": 2.0, "e_dot_range_deg_s": 10.0},
    "controllers": [
        {"name": "PD", "type": "pd"},
        {"name": "IT2 varying", "type": "fuzzy_varying", "sets": "it2", "lambda": [1.0, 1.9]},
        {"name": "T1 fixed", "type": "fuzzy_fixed", "sets": "t1", "engine": "t1"},
    ],
    "record": {"sinks": []},
}


class Hang(Exception):
    """A mutant ran past its time."""


@dataclasses.dataclass
class Outcome:
    target: str
    mutation: str
    code: int | None
    stderr: str
    problem: str | None


@dataclasses.dataclass
class Target:
    """A command and its seed: ``write(folder, rng)`` writes one mutant and returns (the mutation
    said in words, the CLI arguments)."""

    name: str
    write: Callable[[Path, random.Random], tuple[str, list[str]]]


# --- mutations ---------------------------------------------------------------------------------


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path of a YAML document (mapping keys and list indices)."""
    out = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        out.append(prefix + (key,))
        out += _paths(value, prefix + (key,))
    return out


def mutate_document(document: dict, rng: random.Random | None, keep: Callable[[tuple], bool] = lambda path: True) -> tuple[dict, str]:
    """One to three structural mutations of ``document``, each at a path ``keep`` allows; the
    mutant and its description (``rng`` None: the document itself, the seed)."""
    mutant, said = copy.deepcopy(document), []
    if rng is None:
        return mutant, "seed"
    for _ in range(rng.choice([1, 1, 2, 3])):
        if not isinstance(mutant, dict) or not [p for p in _paths(mutant) if keep(p)]:
            break
        mutant, one = _mutate_once(mutant, rng, keep)
        said.append(one)
    return mutant, "; ".join(said)


def _mutate_once(document: dict, rng: random.Random, keep: Callable[[tuple], bool]) -> tuple[dict, str]:
    mutant = copy.deepcopy(document)
    paths = [p for p in _paths(mutant) if keep(p)]
    path = rng.choice(paths)
    parent = mutant
    for part in path[:-1]:
        parent = parent[part]
    last = path[-1]
    kind = rng.choice(["delete", "odd", "odd", "odd", "typo", "duplicate"])
    where = ".".join(map(str, path))
    if kind == "delete":
        del parent[last]
    elif kind == "odd":
        value = rng.choice(ODD_VALUES)
        parent[last] = value
        where += f"={value!r}"
    elif kind == "typo" and isinstance(parent, dict):
        parent[f"{last}x" if rng.random() < 0.5 else str(last)[:-1] or "x"] = parent.pop(last)
    elif isinstance(parent, list):
        parent.insert(last, copy.deepcopy(parent[last]))
        kind = "duplicate"
    else:
        parent[last] = [parent[last]]
        kind = "listed"
    return mutant, f"{kind} {where}"


_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def mutate_text(text: str, rng: random.Random | None) -> tuple[str, str]:
    """One textual mutation of a file's text; the mutant and its description (``rng`` None: the text)."""
    if rng is None:
        return text, "seed"
    lines = text.splitlines()
    k = rng.randrange(len(lines))
    kind = rng.choice(["delete", "duplicate", "truncate", "number", "number", "number", "garbage"])
    if kind == "delete":
        del lines[k]
    elif kind == "duplicate":
        lines.insert(k, lines[k])
    elif kind == "truncate":
        return text[: rng.randrange(len(text))], f"truncate at {k}"
    elif kind == "number":
        numbers = [m for line in [lines[k]] for m in _NUMBER.finditer(line)]
        if numbers:
            m = rng.choice(numbers)
            lines[k] = lines[k][: m.start()] + rng.choice(["nan", "1e999", "-5", "x", "", "0", "1e-320", "3.5.1"]) + lines[k][m.end() :]
    else:
        lines[k] = lines[k][: rng.randrange(len(lines[k]) + 1)] + rng.choice(["]", "'", "<", "\x00", "=", "[[", "&"])
    return "\n".join(lines) + "\n", f"{kind} line {k + 1}"


# --- targets -----------------------------------------------------------------------------------


def _dump(path: Path, document: Any) -> Path:
    path.write_text(yaml.safe_dump(document, allow_unicode=True, sort_keys=False))
    return path


def _identify_seed(folder: Path) -> dict:
    """A CSV log of the parallel robot (40 samples) and an identification of two frictions."""
    t = [0.01 * k for k in range(40)]
    rows = ["t,q_joint1,q_joint2,tau_joint1,tau_joint2"]
    for k, s in enumerate(t):
        rows.append(f"{s:.2f},{0.001 * k * k:.6f},{-0.0005 * k * k:.6f},{2.0 + (k % 5):.3f},{-1.0 - (k % 3):.3f}")
    (folder / "log.csv").write_text("\n".join(rows) + "\n")
    return {
        "name": "fuzz",
        "robot": "parallel",
        "parameters": [{"key": "joints.joint1.friction", "low": 0, "high": 5}, {"key": "joints.joint2.damping", "low": 0, "high": 5}],
        "recordings": [{"path": "log.csv"}],
    }


def identify_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    seed = _identify_seed(folder)
    if rng is not None and rng.random() < 0.3:  # the log's text, under a valid config
        text, said = mutate_text((folder / "log.csv").read_text(), rng)
        (folder / "log.csv").write_text(text)
        document, said = seed, f"log.csv: {said}"
    else:
        document, said = mutate_document(seed, rng)
    return said, ["identify", str(_dump(folder / "identify.yaml", document)), "--logs", str(folder / "logs")]


def calibrate_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    _dump(folder / "base.yaml", {**EXPERIMENT, "controllers": EXPERIMENT["controllers"][:1]})
    seed = {
        "name": "fuzz",
        "base": "base.yaml",
        "budget": 4,
        "tolerance": 0.1,
        "controllers": [{"name": "PD", "space": [{"key": "robots.*.joints.joint1.friction", "low": 0.5, "high": 5, "scale": "log", "scope": "experiment"}]}],
        "objective": {"targets": [{"robot": "parallel", "joint": 1, "value": 1.0}]},
        "sample": {"points": 8, "rounds": 1},
    }
    document, said = mutate_document(seed, rng)
    return said, ["validate", str(_dump(folder / "calibrate.yaml", document))]


def export_c_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    document, said = mutate_document(EXPERIMENT, rng)
    args = ["export-c", str(_dump(folder / "exp.yaml", document)), "--controller", "IT2 varying", "--robot", "parallel", "--out", str(folder / "c")]
    if rng is not None and rng.random() < 0.2:
        k = rng.randrange(2, len(args))
        args[k] = rng.choice(["", "nope", "-x", "IT2  varying"])
        said += f"; argument {k} changed"
    return said, args


def export_fis_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    document, said = mutate_document(EXPERIMENT, rng)
    controller = "T1 fixed" if rng is None else rng.choice(["T1 fixed", "T1 fixed", "IT2 varying", "PD", "none"])
    out = folder / ("x.fis" if rng is None else rng.choice(["x.fis", "x.fis", "x.xml", "x.txt"]))
    return f"{said}; --controller {controller}; {out.name}", ["export-fis", str(_dump(folder / "exp.yaml", document)), "--controller", controller, "--out", str(out)]


def fis_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    source = ROOT / "examples" / "fuzzy" / "controller_it2.fis"
    if rng is None or rng.random() < 0.5:
        text, suffix = source.read_text(), ".fis"
    else:  # FML: the type-1 TSK tipper of mrrsim's FML tests
        text, suffix = (ROOT / "tests" / "data" / "fuzzy" / "tipper_tsk.xml").read_text(), ".xml"
    mutant, said = mutate_text(text, rng)
    path = folder / f"system{suffix}"
    path.write_text(mutant)
    at = ["--at", "0.1,-0.2"] if rng is None else rng.choice([["--at", "0.1,-0.2"], ["--at", "x"], ["--at", "1e999,0"], [], ["--at", "0.5"]])
    return f"{suffix}: {said}; {' '.join(at)}", ["fis", str(path), *at]


def tune_target(folder: Path, rng: random.Random) -> tuple[str, list[str]]:
    _dump(folder / "base.yaml", EXPERIMENT)
    seed = {
        "name": "fuzz",
        "base": "base.yaml",
        "budget": 3,
        "sampler": {"kind": "random", "seed": 1, "population": 2},
        "controllers": [{"name": "IT2 varying", "space": [{"key": "tuning.kp", "low": 50, "high": 300}, {"key": "lambda.0", "low": 0.5, "high": 2.0}]}],
        "training": {"seeds": [1], "conditions": [{"name": "quiet", "set": {"sensor.noise_std_deg": 0.0}}]},
    }
    document, said = mutate_document(seed, rng, keep=lambda path: path[0] != "budget")  # a study stays tiny
    args = ["tune", str(_dump(folder / "tune.yaml", document)), "--out", str(folder / "out"), "--quiet", "--set", "budget=3"]
    return said, args


TARGETS = [
    Target("identify", identify_target),
    Target("calibrate", calibrate_target),
    Target("export-c", export_c_target),
    Target("export-fis", export_fis_target),
    Target("fis", fis_target),
    Target("tune", tune_target),
]


# --- running -----------------------------------------------------------------------------------


def _alarm(signum, frame):
    raise Hang()


#: A further line of a refusal: another wrong key of the same file (``<file>: <key>: …``), or an
#: indented example of what to write.
_FURTHER = re.compile(r"^(\S+\.(yaml|yml|fis|xml|fml|csv|urdf|xacro)( \(with [^)]*\))?: \S.*|  \S.*)$")


def refusal_problem(stderr: str, command: str) -> str | None:
    """What is wrong with a refusal's stderr, or None: one line ``mrrsim COMMAND: …`` (argparse's
    usage and error for a bad argument), followed only by further lines of the same config error
    (each naming its file and key) or an indented example; never a traceback."""
    if "Traceback" in stderr:
        return "a traceback on stderr"
    lines = [line for line in stderr.splitlines() if line.strip() and not line.startswith("warning: ")]
    if not lines:
        return "a non-zero exit with nothing on stderr"
    if lines[0].startswith("usage:"):
        return None if lines[-1].startswith(f"mrrsim {command}: error:") else "argparse's usage without its error line"
    if not lines[0].startswith(f"mrrsim {command}: "):
        return f"stderr does not start with 'mrrsim {command}: ': {lines[0][:120]!r}"
    odd = [line for line in lines[1:] if not _FURTHER.match(line)]
    return f"a line that is neither a config error nor an example: {odd[0][:160]!r}" if odd else None


def run_mutant(target: Target, rng: random.Random | None, timeout: float) -> Outcome:
    """Write one mutant of ``target`` in a fresh folder (``rng`` None: its seed), run it, and judge it."""
    from mrrsim.cli import main

    folder = Path(tempfile.mkdtemp(prefix=f"fuzz-{target.name}-"))
    try:
        said, args = target.write(folder, rng)
        out, err = io.StringIO(), io.StringIO()
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout)
        code, problem = None, None
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                code = main(args)
        except Hang:
            problem = f"no answer within {timeout:g} s"
        except SystemExit as exit_:  # argparse's own refusal: its usage and one error line
            code = exit_.code if isinstance(exit_.code, int) else 2
            if code != 0 and not err.getvalue().strip().splitlines()[-1].startswith(f"mrrsim {args[0]}: error:"):
                problem = "argparse exit without its error line"
        except BaseException as exception:  # noqa: BLE001 - the fuzzer's finding
            problem = f"traceback: {type(exception).__name__}: {' '.join(str(exception).split())[:300]}"
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        text = err.getvalue()
        if problem is None and code not in (0, None):
            problem = refusal_problem(text, args[0])
        return Outcome(target.name, said, code, text[-500:], problem)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def fuzz(mutants: dict[str, int], seed: int = 0, timeout: float = 30.0) -> list[Outcome]:
    """``mutants[name]`` mutants of each target, drawn from ``seed``."""
    outcomes = []
    for target in TARGETS:
        rng = random.Random(f"{seed}-{target.name}")
        for _ in range(mutants.get(target.name, 0)):
            outcomes.append(run_mutant(target, rng, timeout))
    return outcomes


def summary(outcomes: list[Outcome]) -> str:
    """Per target: mutants, exits 0, one-line refusals, and the offending ones."""
    lines = ["| target | mutants | exit 0 | one-line refusal | offending |", "|---|---:|---:|---:|---:|"]
    for target in dict.fromkeys(o.target for o in outcomes):
        mine = [o for o in outcomes if o.target == target]
        ok = sum(o.problem is None and o.code == 0 for o in mine)
        refused = sum(o.problem is None and o.code != 0 for o in mine)
        lines.append(f"| {target} | {len(mine)} | {ok} | {refused} | {len(mine) - ok - refused} |")
    for o in outcomes:
        if o.problem is not None:
            lines.append(f"{o.target}: {o.mutation}: {o.problem}\n    {o.stderr.strip()[-300:]}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mutants", type=int, default=100, help="mutants per target (default 100)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=30.0, help="seconds per mutant")
    parser.add_argument("--only", default="", help="targets, comma-separated (default all)")
    args = parser.parse_args(argv)
    names = [t.name for t in TARGETS if not args.only or t.name in args.only.split(",")]
    start = time.perf_counter()
    outcomes = fuzz({name: args.mutants for name in names}, args.seed, args.timeout)
    print(summary(outcomes))
    print(f"{len(outcomes)} mutants in {time.perf_counter() - start:.0f} s")
    return 1 if any(o.problem for o in outcomes) else 0


if __name__ == "__main__":
    sys.exit(main())
