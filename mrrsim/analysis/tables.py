"""The layouts of Tables 4.3 and 4.4: MSE and PIm per joint and controller, with effort, and,
where the run compares with the thesis's (the caller says for which robots:
:mod:`mrrsim.experiment.thesis_world`), each of the thesis's cells beside ours with its ratio and
predicted range, and the thesis's claims marked per cell (:mod:`mrrsim.analysis.beside_thesis`)."""

from __future__ import annotations

from typing import Protocol


from mrrsim.analysis.metrics import SATURATED, Metrics, pim
from mrrsim.analysis.beside_thesis import cells, claims, finished_mse, plants_in_range
from mrrsim.analysis.thesis import TABLE_OF, TABLES_4_3_4_4


class _Result(Protocol):
    robot: str
    controller: str
    metrics: Metrics | None
    failure: str | None


def _fmt_pim(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


def results_table(
    results: list[_Result], robot: str, baseline: str, window: str, with_thesis: bool = False
) -> str:
    """A Markdown table for one robot: per joint MSE (deg²) and PIm (%), RMS and peak τ (N·m),
    and, ``with_thesis`` (the run is the thesis's), every cell beside the thesis's
    (:func:`beside_table`). A controller that sat at a torque limit on more than
    :data:`SATURATED` of the window's ticks is marked † and named below the table with each such
    joint's share."""
    rows = [r for r in results if r.robot == robot]
    base = next((r for r in rows if r.controller == baseline), None)
    base_mse = base.metrics.mse_deg2 if base is not None and base.metrics is not None else None
    n_joints = next((len(r.metrics.mse_deg2) for r in rows if r.metrics is not None), 0)
    head = ["controller"]
    for j in range(1, n_joints + 1):
        head += [f"joint {j} MSE (deg²)", f"joint {j} PIm (%)"]
    head += [f"RMS τ{j} (N·m)" for j in range(1, n_joints + 1)] + [f"peak τ{j} (N·m)" for j in range(1, n_joints + 1)]
    own = f", the thesis's robot (Table {TABLE_OF[robot]})" if with_thesis and robot in TABLE_OF else ""
    lines = [
        f"**{robot}**{own}: MSE over {window}; PIm against {baseline}.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    saturated = []
    for r in rows:
        cells = [r.controller]
        if r.metrics is not None and r.metrics.saturated:
            cells = [f"{r.controller} †"]
            shares = ", ".join(f"joint {j + 1} {100 * v:.1f} %" for j, v in enumerate(r.metrics.saturation) if v > SATURATED)
            saturated.append(f"{r.controller} ({shares})")
        if r.metrics is None:
            cells += [f"failed: {r.failure}"] + [""] * (len(head) - 2)
        else:
            m = r.metrics
            gain = pim(base_mse, m.mse_deg2) if base_mse is not None and r.controller != baseline else [None] * n_joints
            for j in range(n_joints):
                cells += [f"{m.mse_deg2[j]:.4f}", _fmt_pim(None if gain[j] is None else float(gain[j]))]
            cells += [f"{v:.3f}" for v in m.rms_torque] + [f"{v:.2f}" for v in m.peak_torque]
        lines.append("| " + " | ".join(cells) + " |")
    if saturated:
        lines += ["", f"† at the torque limit on more than {100 * SATURATED:g} % of the window's ticks: " + "; ".join(saturated) + "."]
    if with_thesis:
        lines += ["", beside_table(results, robot, baseline)]
    return "\n".join(lines)


def beside_table(results: list[_Result], robot: str, baseline: str) -> str:
    """Each of ``robot``'s cells that the thesis printed: the thesis's MSE (PIm), ours, ours ÷ the
    thesis's, the calibration's predicted range and whether ours lies in it
    (:mod:`mrrsim.analysis.beside_thesis`)."""
    mse = finished_mse(results)
    base = mse.get((robot, baseline))
    printed = TABLES_4_3_4_4.get(robot, {})
    lines = [
        f"Beside Table {TABLE_OF.get(robot, '4.3/4.4')}, MSE (deg²) with PIm (%) in brackets; predicted: the calibration's "
        f"min–max over the {plants_in_range()} protocol plants other than this one (configs/calibrate/thesis_plant/).",
        "",
        "| controller | joint | thesis | ours | ours ÷ thesis | predicted | inside |",
        "|---|---|---|---|---|---|---|",
    ]
    for cell in cells(mse, robot):
        thesis_pim = printed[cell.controller][1][cell.joint - 1]
        gain = None if base is None or cell.controller == baseline else float(pim(base, mse[(robot, cell.controller)])[cell.joint - 1])
        band = "–" if cell.predicted is None else f"{cell.predicted[0]:.4f}–{cell.predicted[1]:.4f}"
        inside = {None: "–", True: "yes", False: "**no**"}[cell.inside]
        lines.append(
            f"| {cell.controller} | {cell.joint} | {cell.thesis:.4f} ({_fmt_pim(thesis_pim)}) | {cell.ours:.4f} ({_fmt_pim(gain)}) "
            f"| {cell.ratio:.3f} | {band} | {inside} |"
        )
    return "\n".join(lines)


def claims_table(results: list[_Result], robots: list[str]) -> str:
    """The thesis's claims (:data:`~mrrsim.analysis.beside_thesis.CLAIMS`), each marked holds or
    fails on every cell of ``robots``' runs (every claim holds on every cell of the thesis's own)."""
    marks = claims(finished_mse(results), robots)
    labels = list(next(iter(marks.values()), {}))
    lines = [
        "The thesis's claims on this run, per cell (MSE; each holds on every cell of Tables 4.3/4.4):",
        "",
        "| claim | " + " | ".join(labels) + " |",
        "|" + "---|" * (len(labels) + 1),
    ]
    for name, row in marks.items():
        lines.append(f"| {name} | " + " | ".join({None: "–", True: "holds", False: "**fails**"}[row[c]] for c in labels) + " |")
    return "\n".join(lines)


def all_tables(results: list[_Result], baseline: str, window: str, thesis: frozenset[str] = frozenset()) -> str:
    """Every robot's table; the robots in ``thesis`` with their cells beside the thesis's, and then
    the thesis's claims on those robots."""
    robots = list(dict.fromkeys(r.robot for r in results))
    tables = [results_table(results, robot, baseline, window, robot in thesis) for robot in robots]
    own = [robot for robot in robots if robot in thesis]
    return "\n\n".join(tables + ([claims_table(results, own)] if own else []))
