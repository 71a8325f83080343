"""The layouts of Tables 4.3 and 4.4: MSE and PIm per joint and controller, with effort,
beside the thesis's printed values where the run compares with the thesis's (the caller says for
which robots: :mod:`mrrsim.experiment.thesis_world`) and the controller is one of its own."""

from __future__ import annotations

from typing import Protocol


from mrrsim.analysis.metrics import SATURATED, Metrics, pim
from mrrsim.analysis.thesis import TABLES_4_3_4_4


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
    and, ``with_thesis`` (the run is the thesis's), its MSE (PIm) where it printed one. A
    controller that sat at a torque limit on more than :data:`SATURATED` of the window's ticks is
    marked † and named below the table with each such joint's share."""
    rows = [r for r in results if r.robot == robot]
    base = next((r for r in rows if r.controller == baseline), None)
    base_mse = base.metrics.mse_deg2 if base is not None and base.metrics is not None else None
    n_joints = next((len(r.metrics.mse_deg2) for r in rows if r.metrics is not None), 0)
    thesis = TABLES_4_3_4_4.get(robot, {}) if with_thesis else {}
    head = ["controller"]
    for j in range(1, n_joints + 1):
        head += [f"joint {j} MSE (deg²)", f"joint {j} PIm (%)"]
    head += [f"RMS τ{j} (N·m)" for j in range(1, n_joints + 1)] + [f"peak τ{j} (N·m)" for j in range(1, n_joints + 1)]
    if thesis:
        head += [f"thesis joint {j} MSE (PIm)" for j in range(1, n_joints + 1)]
    lines = [
        f"**{robot}**: MSE over {window}; PIm against {baseline}.",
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
            if thesis:
                mse, p = thesis.get(r.controller, ((None,) * n_joints, (None,) * n_joints))
                cells += [
                    "–" if mse[j] is None else f"{mse[j]:.4f} ({_fmt_pim(p[j])})"
                    for j in range(min(n_joints, len(mse)))
                ]
        lines.append("| " + " | ".join(cells) + " |")
    if saturated:
        lines += ["", f"† at the torque limit on more than {100 * SATURATED:g} % of the window's ticks: " + "; ".join(saturated) + "."]
    return "\n".join(lines)


def all_tables(results: list[_Result], baseline: str, window: str, thesis: frozenset[str] = frozenset()) -> str:
    """Every robot's table; the robots in ``thesis`` with the thesis's columns."""
    robots = list(dict.fromkeys(r.robot for r in results))
    return "\n\n".join(results_table(results, robot, baseline, window, robot in thesis) for robot in robots)
