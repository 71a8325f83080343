"""README's headline table is the main job's golden run (tests/experiment/golden/paper.json, which
the regression holds to what `mrrsim run configs/paper.yaml` gives), rounded as printed: every MSE,
PIm, ratio, thesis value and claim mark, and its sentence that every cell lies in its predicted range."""

from __future__ import annotations

import json
from pathlib import Path

from mrrsim.analysis.beside_thesis import claims, predicted_ranges
from mrrsim.analysis.thesis import PRINTED_4_3_4_4

ROOT = Path(__file__).resolve().parents[2]
MARKER = "<!-- results: held to tests/experiment/golden/paper.json by tests/system/test_readme_results.py -->"


def _tables() -> list[list[list[str]]]:
    """The Markdown tables after the marker, each as rows of cells (the header first, no rule)."""
    lines = (ROOT / "README.md").read_text().split(MARKER, 1)[1].splitlines()
    tables, current = [], []
    for line in lines:
        if line.startswith("|"):
            if "---" not in line:
                current.append([c.strip() for c in line.strip("|").split("|")])
        elif current:
            tables.append(current)
            current = []
            if len(tables) == 2:
                break
        elif line.startswith("#"):
            break
    return tables


def _golden() -> dict[str, dict[str, list[float]]]:
    return json.loads((ROOT / "tests" / "experiment" / "golden" / "paper.json").read_text())["mse_deg2"]


def test_the_readme_table_is_the_golden_run_rounded_as_printed():
    cells, marks = _tables()
    golden = _golden()
    head, rows = cells[0], cells[1:]
    controllers = head[1:]
    assert controllers == list(PRINTED_4_3_4_4["parallel"])
    assert len(rows) == 12  # 2 robots × 2 joints × (ours, thesis, ratio)
    for row in rows:
        label, values = row[0], row[1:]
        where, kind = label.split(", ", 1)
        robot, joint = where.split(" j")
        j = int(joint) - 1
        pd = golden[robot]["PD"][j]
        for name, text in zip(controllers, values):
            ours = golden[robot][name][j]
            mse, pim = PRINTED_4_3_4_4[robot][name][0][j], PRINTED_4_3_4_4[robot][name][1][j]
            if kind == "ours":
                expected = f"{ours:.4f}" + ("" if name == "PD" else f" ({(pd - ours) / pd * 100:.1f})")
            elif kind == "thesis":
                expected = mse + ("" if pim == "–" else f" ({pim})")
            else:
                assert kind == "ours ÷ thesis", label
                expected = f"{ours / float(mse):.2f}"
            assert text == expected, (label, name)
    labels = marks[0][1:]
    assert labels == ["parallel j1", "parallel j2", "perpendicular j1", "perpendicular j2"]
    def holds(claim: str, m: dict[str, float]) -> bool:  # the claims written out here, on one cell's MSEs
        fuzzy = ["T1 fixed", "T1 varying", "IT2 fixed", "IT2 varying"]
        return {
            "every fuzzy controller beats PD": all(m[c] < m["PD"] for c in fuzzy),
            "varying beats fixed (T1 and IT2)": m["T1 varying"] < m["T1 fixed"] and m["IT2 varying"] < m["IT2 fixed"],
            "IT2 fixed beats T1 fixed": m["IT2 fixed"] < m["T1 fixed"],
            "IT2 varying beats T1 varying": m["IT2 varying"] < m["T1 varying"],
            "IT2 varying is the best of the five": min(m, key=m.get) == "IT2 varying",
        }[claim]

    assert [row[0] for row in marks[1:]] == list(claims({}, []))  # every claim the tables mark, in their order
    for row in marks[1:]:
        expected = []
        for label in labels:
            robot, joint = label.split(" j")
            cell = {name: values[int(joint) - 1] for name, values in golden[robot].items()}
            expected.append("holds" if holds(row[0], cell) else "**fails**")
        assert row[1:] == expected, row[0]


def test_every_cell_of_the_golden_run_is_inside_its_predicted_range():
    """What the README says under its table: ratios 0.64–1.27, each cell in the min–max of the
    protocol's 23 other plants, and every PD cell within ±10 % of the thesis's."""
    golden, ranges = _golden(), predicted_ranges()
    ratios = []
    for robot, rows in golden.items():
        for name, values in rows.items():
            for j, value in enumerate(values):
                low, high = ranges[robot][name][j]
                assert low <= value <= high, (robot, name, j + 1)
                ratios.append(value / float(PRINTED_4_3_4_4[robot][name][0][j]))
    assert len(ratios) == 20 and f"{min(ratios):.2f}–{max(ratios):.2f}" == "0.64–1.27"
    pd = [golden[robot]["PD"][j] / float(PRINTED_4_3_4_4[robot]["PD"][0][j]) for robot in golden for j in range(2)]
    assert all(0.9 <= r <= 1.1 for r in pd), pd  # the calibration's tolerance, after rounding the plant
    assert "within 0.64–1.27 of the thesis's" in (ROOT / "README.md").read_text().replace("\n", " ")


def test_the_readme_s_margin_of_t1_varying_over_it2_varying_on_joint_1_is_the_golden_run_s():
    """"On joint 1 IT2 varying loses to T1 varying by 0.07 % in both configurations"."""
    golden = _golden()
    margins = {robot: (rows["IT2 varying"][0] / rows["T1 varying"][0] - 1) * 100 for robot, rows in golden.items()}
    assert [f"{m:.2f}" for m in margins.values()] == ["0.07", "0.07"], margins
    assert "IT2 varying loses to T1 varying by 0.07 %" in (ROOT / "README.md").read_text().replace("\n  ", " ")

