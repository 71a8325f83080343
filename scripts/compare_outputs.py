"""Compare what two trees of mrrsim write for the same experiment, array by array and message by
message: a refactor must change none of it.

    python scripts/compare_outputs.py OLD_TREE NEW_TREE [--config configs/paper.yaml]
        [--set KEY=VALUE ...] [--work DIR]

Each tree runs ``mrrsim run`` from its own sources (its folder first on ``sys.path``, in a fresh
interpreter) on its own copy of the config, recorded by every sink (MCAP, Parquet, Rerun). Then:

- ``results.json`` and ``table.md``: equal, value for value (floats bit for bit), but for the
  run's metadata (``METADATA``: the commit, the times, the paths of its own files);
- every Parquet file: the same columns, each array bit for bit (NaN equal to NaN);
- every MCAP file: the same channels and schemas, and the same messages in the same order, each
  message's topic, sequence, log time, publish time and bytes; the metadata records but for
  ``METADATA``'s keys;
- every Rerun file: ``rerun rrd compare --unordered`` (which ignores the ``log_time`` timeline,
  the wall clock's; unordered, since the SDK's batching into chunks depends on timing: two runs
  of one tree differ in their chunks' rows, 1 against 200, not in their data).

The resolved ``config.yaml`` is not compared: it names each tree's own files.

It prints one line per file and the counts, and exits 1 on the first difference of each file
listed, 0 when everything is equal. The old tree is typically a ``git worktree`` of main before the
change: ``git worktree add /tmp/old main``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

#: Keys of a run's metadata that differ between any two runs: from which commit, and when
#: (results.json's provenance, the MCAP files' ``versions`` record).
METADATA = {"git_commit", "utc"}

#: mrrsim run from a tree's sources: the tree first on sys.path, and on mrrsim's own path too, so that
#: the packages the install maps (mrrsim.configs, mrrsim.models: the tree's configs/ and models/) are
#: the tree's. Without a tree, the installed mrrsim.
_RUN = """import sys
tree = sys.argv[1]
if tree:
    sys.path.insert(0, tree)
    import mrrsim
    mrrsim.__path__.append(tree)
from mrrsim.cli import main
sys.exit(main(sys.argv[2:]))"""


def run_tree(tree: Path | None, config: str, overrides: list[str], logs: Path) -> Path:
    """Run the experiment with the tree's own mrrsim (None: the installed one, on its shipped
    config of that name); its run directory."""
    sets = [a for kv in ["record.sinks=[mcap,parquet,rerun]", *overrides] for a in ("--set", kv)]
    if tree is None:
        from mrrsim.resources import configs_dir

        path = configs_dir() / Path(config).relative_to("configs")
    else:
        path = tree / config
    command = [sys.executable, "-P", "-c", _RUN, "" if tree is None else str(tree), "run", str(path), "--logs", str(logs)]
    done = subprocess.run([*command, "--quiet", "--no-figures", *sets], capture_output=True, text=True, cwd=logs.parent)
    if done.returncode != 0:
        raise SystemExit(f"{tree}: mrrsim run failed ({done.returncode}):\n{done.stderr[-3000:]}")
    (directory,) = [p for p in logs.iterdir() if p.is_dir()]
    return directory


def _strip(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in METADATA}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def _first_difference(a: Any, b: Any, where: str = "") -> str | None:
    if type(a) is not type(b):
        return f"{where}: {type(a).__name__} ≠ {type(b).__name__}"
    if isinstance(a, dict):
        if a.keys() != b.keys():
            return f"{where}: keys {sorted(a.keys() ^ b.keys())}"
        return next((d for k in a if (d := _first_difference(a[k], b[k], f"{where}.{k}"))), None)
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} ≠ {len(b)} items"
        return next((d for i, (x, y) in enumerate(zip(a, b)) if (d := _first_difference(x, y, f"{where}[{i}]"))), None)
    same = a == b or (isinstance(a, float) and np.isnan(a) and np.isnan(b))
    return None if same else f"{where}: {a!r} ≠ {b!r}"


def compare_json(a: Path, b: Path) -> str | None:
    return _first_difference(_strip(json.loads(a.read_text())), _strip(json.loads(b.read_text())))


def compare_text(a: Path, b: Path) -> str | None:
    return None if a.read_text() == b.read_text() else "the text differs"


def compare_parquet(a: Path, b: Path) -> str | None:
    import pyarrow.parquet as pq

    ta, tb = pq.read_table(a), pq.read_table(b)
    if ta.column_names != tb.column_names:
        return f"columns {sorted(set(ta.column_names) ^ set(tb.column_names))}"
    for name in ta.column_names:
        x, y = ta.column(name).to_numpy(zero_copy_only=False), tb.column(name).to_numpy(zero_copy_only=False)
        numeric = x.dtype.kind in "fc"
        if x.dtype != y.dtype or x.shape != y.shape or not np.array_equal(x, y, equal_nan=numeric):
            return f"column {name}"
    return None


def _mcap(path: Path) -> tuple[list, list, list]:
    from mcap.reader import make_reader

    with path.open("rb") as f:
        reader = make_reader(f)
        messages = [
            (channel.topic, schema.name if schema else None, m.sequence, m.log_time, m.publish_time, bytes(m.data))
            for schema, channel, m in reader.iter_messages(log_time_order=False)
        ]
        f.seek(0)
        metadata = [(r.name, _strip(dict(r.metadata))) for r in make_reader(f).iter_metadata()]
        f.seek(0)
        summary = make_reader(f).get_summary()
        channels = sorted((c.topic, c.message_encoding, dict(c.metadata)) for c in summary.channels.values())
    return messages, metadata, channels


def compare_mcap(a: Path, b: Path) -> str | None:
    (ma, da, ca), (mb, db, cb) = _mcap(a), _mcap(b)
    if ca != cb:
        return "the channels differ"
    if len(ma) != len(mb):
        return f"{len(ma)} ≠ {len(mb)} messages"
    for k, (x, y) in enumerate(zip(ma, mb)):
        if x != y:
            fields = ("topic", "schema", "sequence", "log time", "publish time", "bytes")
            return f"message {k} ({x[0]}): its {next(f for f, p, q in zip(fields, x, y) if p != q)}"
    return None if da == db else "the metadata records differ"


def compare_rrd(a: Path, b: Path) -> str | None:
    rerun = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    done = subprocess.run([rerun, "rrd", "compare", "--unordered", str(a), str(b)], capture_output=True, text=True)
    return None if done.returncode == 0 else (done.stderr or done.stdout).strip().splitlines()[-1][:300]


COMPARES = {".json": compare_json, ".md": compare_text, ".parquet": compare_parquet, ".mcap": compare_mcap,
            ".rrd": compare_rrd}  # fmt: skip


def compare_runs(old: Path, new: Path) -> tuple[dict[str, int], list[str]]:
    """Every file of the two run directories that :data:`COMPARES` reads: counts per kind, and the
    differences (a file on one side only is one)."""
    names = {p.name for p in old.iterdir()} | {p.name for p in new.iterdir()}
    counts: dict[str, int] = {}
    differences = []
    for name in sorted(names):
        compare = COMPARES.get(Path(name).suffix)
        if compare is None:
            continue
        if not (old / name).is_file() or not (new / name).is_file():
            differences.append(f"{name}: only in {'old' if (old / name).is_file() else 'new'}")
            continue
        counts[Path(name).suffix] = counts.get(Path(name).suffix, 0) + 1
        if (difference := compare(old / name, new / name)) is not None:
            differences.append(f"{name}: {difference}")
    return counts, differences


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old", type=Path, help="the tree before the change (e.g. a git worktree of main)")
    parser.add_argument("new", type=Path, help="the tree after it")
    parser.add_argument("--config", default="configs/paper.yaml", help="the experiment, relative to each tree")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an override (repeatable)")
    parser.add_argument("--work", type=Path, help="where the runs go (default: a temporary folder)")
    args = parser.parse_args(argv)
    work = args.work or Path(tempfile.mkdtemp(prefix="compare-outputs-"))
    runs = []
    for side, tree in (("old", args.old), ("new", args.new)):
        logs = work / side / "logs"
        logs.mkdir(parents=True, exist_ok=True)
        runs.append(run_tree(tree.resolve(), args.config, args.set, logs))
    counts, differences = compare_runs(*runs)
    shown = ", ".join(f"{n} {suffix}" for suffix, n in sorted(counts.items()))
    print(f"compared {sum(counts.values())} files ({shown}) of {args.config} {' '.join(args.set)}")
    for line in differences:
        print(f"DIFFERS {line}")
    print("every array and message equal" if not differences else f"{len(differences)} file(s) differ")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
