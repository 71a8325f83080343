"""scripts/compare_outputs.py, the refactors' check, can fail: two runs of the installed mrrsim with
one seed compare equal in every file, and with another seed (other encoder noise) differ in each.
(Running a tree's own sources, as the script does for OLD_TREE and NEW_TREE, compiles that tree's
kernels afresh: tens of seconds, so the test runs the installed mrrsim.)"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from compare_outputs import compare_runs, run_tree  # noqa: E402

SHORT = ["sim.duration=0.3", "robots=[parallel]", "sensor.noise_std_deg=0.05"]


def test_equal_runs_compare_equal_and_another_seed_differs_in_every_file(tmp_path):
    runs = {}
    for name, seed in (("a", 0), ("b", 0), ("c", 1)):
        logs = tmp_path / name / "logs"
        logs.mkdir(parents=True)
        overrides = [*SHORT, f"seed={seed}", "controllers=[{name: PD, type: pd}]", "baseline=PD"]
        runs[name] = run_tree(None, "configs/paper.yaml", overrides, logs)  # the installed mrrsim
    counts, differences = compare_runs(runs["a"], runs["b"])
    assert counts == {".json": 2, ".md": 1, ".mcap": 1, ".parquet": 1, ".rrd": 1} and differences == []
    counts, differences = compare_runs(runs["a"], runs["c"])
    assert sorted(d.split(":")[0] for d in differences) == sorted(
        ["results.json", "table.md", "parallel__pd.mcap", "parallel__pd.parquet", "parallel__pd.rrd"]
    ), differences

