"""A user's .fis controller tuned as the docs say: your .fis → mrrsim tune → best-*.fis, through the
command line, starting from the user's file (a rules_file controller's entry, dumped whole by the
search space and best.yaml, is not read as naming the consequents the file gives)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import yaml

from mrrsim.fuzzy.io import read_fis

FIS = Path(__file__).parents[2] / "examples" / "fuzzy" / "controller_it2.fis"


def test_a_fis_controller_is_tuned_from_the_user_s_file_and_its_best_written_as_fis(tmp_path, mrrsim_cli):
    shutil.copy(FIS, tmp_path / "mine.fis")
    base = {
        "name": "mine", "robots": ["parallel"], "sim": {"duration": 0.3},
        "reference": {"kind": "sine", "amplitude_deg": 20.0, "frequency_hz": 0.5},
        "tuning": {"kp": 150.0, "kd": 15.0, "fuzzy_gain": 10.0, "e_range_deg": 2.0, "e_dot_range_deg_s": 10.0},
        "controllers": [{"name": "PD", "type": "pd"}, {"name": "mine", "type": "fuzzy_fixed", "sets": "it2", "rules_file": "mine.fis"}],
    }  # fmt: skip
    tune = {
        "name": "fis", "base": "base.yaml", "budget": 3, "effort": None,
        "sampler": {"kind": "random", "seed": 1, "population": 2},
        "controllers": [{"name": "mine", "space": [
            {"key": "tuning.fuzzy_gain", "low": 5, "high": 15}, {"key": "tuning.e_range_deg", "low": 1, "high": 3},
            {"key": "tuning.kp.0", "low": 100, "high": 200}]}],
    }  # fmt: skip
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    (tmp_path / "tune.yaml").write_text(yaml.safe_dump(tune))
    checked = mrrsim_cli("validate", str(tmp_path / "tune.yaml"))
    assert checked.returncode == 0, checked.stderr
    done = mrrsim_cli("tune", str(tmp_path / "tune.yaml"), "--out", str(tmp_path / "out"), "--quiet")
    assert done.returncode == 0, done.stderr
    best = yaml.safe_load((tmp_path / "out" / "best.yaml").read_text())
    tuned = next(c for c in best["controllers"] if c["name"] == "mine tuned")
    assert 5 <= tuned["tuning"]["fuzzy_gain"] <= 15 and 100 <= tuned["tuning"]["kp"][0] <= 200
    (written,) = (tmp_path / "out").glob("best-*.fis")
    ours, theirs = read_fis(written), read_fis(FIS)
    assert len(ours.rules) == len(theirs.rules)  # the user's rule base, its sets and consequents kept
    x = np.random.default_rng(0).uniform(-1, 1, (50, 2))
    np.testing.assert_allclose(ours.evaluate(x), theirs.evaluate(x), rtol=0, atol=1e-12)
    rerun = mrrsim_cli("run", str(tmp_path / "out" / "best.yaml"), "--logs", str(tmp_path / "logs"), "--quiet",
                       "--no-figures", "--no-record")  # fmt: skip
    assert rerun.returncode == 0, rerun.stderr
