"""A calibration's report: the accepted set per variant, its figure (parameter pairs), and the
protocol's predicted range per cell of Tables 4.3/4.4 beside the thesis's printed value."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from mrrsim.analysis.thesis import TABLES_4_3_4_4
from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.tune.plants import Plant, VariantMap
from mrrsim.tune.protocol import PlantResult, ProtocolOutcome


def write_set_figures(config: CalibrateConfig, plants: list[Plant], maps: list[VariantMap], directory: Path) -> list[Path]:
    """``set_<variant>.png`` per variant with accepted plants: every pair of its continuous
    parameters, the box samples in grey and the accepted plants in colour (log axes where log)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    for m in maps:
        good = [p for p in plants if p.variant == m.variant and p.accepted]
        if not good or not m.boxes:
            continue
        params = [p for p in m.boxes[-1] if p.continuous]
        rest = [p for p in plants if p.variant == m.variant and not p.accepted and p.phase.startswith("box")]
        n = len(params) - 1
        if n < 1:
            continue
        fig, axes = plt.subplots(n, n, figsize=(2.2 * n + 1, 2.2 * n + 1), squeeze=False)
        for i in range(1, len(params)):
            for j in range(n):
                ax = axes[i - 1][j]
                if j >= i:
                    ax.axis("off")
                    continue
                px, py = params[j], params[i]
                ax.scatter([p.params[px.key] for p in rest], [p.params[py.key] for p in rest], s=2, c="0.8")
                ax.scatter([p.params[px.key] for p in good], [p.params[py.key] for p in good], s=6, c="tab:blue")
                ax.set_xscale("log" if px.scale == "log" else "linear")
                ax.set_yscale("log" if py.scale == "log" else "linear")
                if i == len(params) - 1:
                    ax.set_xlabel(_short(px.key), fontsize=7)
                if j == 0:
                    ax.set_ylabel(_short(py.key), fontsize=7)
                ax.tick_params(labelsize=6)
                ax.minorticks_off()
        fig.suptitle(
            f"{config.name}, {m.variant}: {len(good)} accepted plants (blue) of {len(rest) + len(good)} "
            f"(grey: box samples outside ±{config.tolerance:.0%})",
            fontsize=9,
        )
        fig.tight_layout()
        path = directory / f"set_{m.variant.replace(' ', '_')}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    return files


def _short(key: str) -> str:
    return key.replace("robots.*.joints.", "").replace("robots.*.", "")


def calibration_report(
    config: CalibrateConfig,
    plants: list[Plant],
    maps: list[VariantMap],
    centre: Plant | None,
    chosen: list[Plant],
    protocol: ProtocolOutcome | None,
) -> str:
    targets = ", ".join(f"{t.label} = {t.value:g}" for t in config.objective.targets)
    out = [
        f"# calibrate {config.name}",
        "",
        f"Targets ({config.objective.metric}): {targets}. Accepted: every target within ±{config.tolerance:.0%}.",
        "",
        "| variant | localising trials | best distance | box samples | accepted in the boxes | accepted in all | "
        "boxes | touch the space's bounds | still touch the last box | regions |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m in maps:
        mine = [p for p in plants if p.variant == m.variant]
        local = [p for p in mine if p.phase == "localise"]
        box = [p for p in mine if p.phase.startswith("box")]
        distances = [max(abs(math.log(r)) for r in p.ratios.values()) for p in local if p.ratios]
        best = f"{min(distances):.3f}" if distances else "–"
        out.append(
            f"| {m.variant} | {len(local)} | {best} | {len(box)} | {sum(p.accepted for p in box)} | "
            f"{sum(p.accepted for p in mine)} | {len(m.boxes)} | {', '.join(m.touches_bound) or 'no'} | "
            f"{', '.join(m.still_touching) or 'no'} | {m.regions} |"
        )
    out += ["", "Best distance: max over the targets of |log(ours / target)|; "
            f"±{config.tolerance:.0%} is {math.log1p(config.tolerance):.3f}.", ""]
    for m in maps:
        if m.boxes:
            out.append(f"Last box of {m.variant}: " + "; ".join(f"{p.key} ∈ [{p.bounds[0]:.4g}, {p.bounds[1]:.4g}]" for p in m.boxes[-1]))
            out.append("")
    if centre is not None:
        out += [
            f"Nearest the centre of the set: variant {centre.variant}, {centre.phase} trial {centre.number}: "
            + ", ".join(f"{k} = {_fmt(v)}" for k, v in {**centre.world, **centre.gains}.items())
            + "; ours / target: "
            + ", ".join(f"{k} {v:.3f}" for k, v in centre.ratios.items()),
            "",
        ]
    if protocol is not None:
        out += protocol_tables(protocol)
    return "\n".join(out) + "\n"


def _fmt(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


#: The orderings the thesis claims, per cell (a robot's joint): each is a test on the cell's MSEs.
ORDERINGS: dict[str, Callable[[dict[str, float]], bool]] = {
    "IT2 fixed < T1 fixed": lambda m: m["IT2 fixed"] < m["T1 fixed"],
    "IT2 varying < T1 varying": lambda m: m["IT2 varying"] < m["T1 varying"],
    "varying < fixed (T1 and IT2)": lambda m: m["T1 varying"] < m["T1 fixed"] and m["IT2 varying"] < m["IT2 fixed"],
    "IT2 varying best of the five": lambda m: m["IT2 varying"] == min(m.values()),
    "every fuzzy controller < PD": lambda m: all(v < m["PD"] for k, v in m.items() if k != "PD"),
}


def cells(results: list[PlantResult], baseline: str) -> dict[tuple[str, str, int], tuple[list[float], list[float]]]:
    """(robot, controller, joint) → (MSEs, PIms) over the plants whose comparison ran."""
    out: dict[tuple[str, str, int], tuple[list[float], list[float]]] = {}
    for r in results:
        for robot, controllers in (r.mse or {}).items():
            for controller, mse in controllers.items():
                pim = r.pim(robot, controller, baseline)
                for j, value in enumerate(mse):
                    mses, pims = out.setdefault((robot, controller, j + 1), ([], []))
                    mses.append(value)
                    pims.append(pim[j])
    return out


def _range(values: list[float], printed: float | None, digits: str) -> tuple[str, str]:
    low, mid, high = np.min(values), np.median(values), np.max(values)
    text = f"{low:{digits}} / {mid:{digits}} / {high:{digits}}"
    inside = "–" if printed is None else ("yes" if low <= printed <= high else "no")
    return text, inside


def protocol_tables(protocol: ProtocolOutcome) -> list[str]:
    ran = [r for r in protocol.results if r.mse is not None]
    out = [
        f"## The thesis's protocol on {len(protocol.results)} accepted plants ({len(ran)} ran)",
        "",
        f"Per plant: {protocol.tuned} tuned under the effort rule, then every controller with its values. "
        "Per cell: min / median / max over the plants, the thesis's printed value, and whether it lies inside.",
        "",
    ]
    table = cells(ran, protocol.baseline)
    for robot, label in (("parallel", "Table 4.3 (configuration 1)"), ("perpendicular", "Table 4.4 (configuration 2)")):
        printed = TABLES_4_3_4_4.get(robot, {})
        if not any(k[0] == robot for k in table):
            continue
        out += [f"### {label}", "", "| controller | joint | thesis MSE | predicted MSE | inside? | thesis PIm % | predicted PIm % | inside? |",
                "|---|---|---|---|---|---|---|---|"]
        for controller in protocol.controllers:
            for joint in (1, 2):
                if (robot, controller, joint) not in table:
                    continue
                mses, pims = table[(robot, controller, joint)]
                thesis_mse, thesis_pim = (printed.get(controller) or ((None, None), (None, None)))
                mse_text, mse_in = _range(mses, thesis_mse[joint - 1], ".4g")
                if controller == protocol.baseline:
                    pim_text, pim_in, shown_pim = "–", "–", "–"
                else:
                    pim_text, pim_in = _range(pims, thesis_pim[joint - 1], ".1f")
                    shown_pim = "–" if thesis_pim[joint - 1] is None else f"{thesis_pim[joint - 1]:g}"
                shown_mse = "–" if thesis_mse[joint - 1] is None else f"{thesis_mse[joint - 1]:g}"
                out.append(f"| {controller} | {joint} | {shown_mse} | {mse_text} | {mse_in} | {shown_pim} | {pim_text} | {pim_in} |")
        out.append("")
    out += ["### The thesis's orderings", "", "| ordering | plants where it holds on every cell | per cell (parallel j1, j2; perpendicular j1, j2) |", "|---|---|---|"]
    for name, test in ORDERINGS.items():
        every, per_cell = ordering_shares(ran, test)
        shown = ", ".join(f"{s:.0%}" for s in per_cell)
        out.append(f"| {name} | {every:.0%} ({round(every * len(ran))} of {len(ran)}) | {shown} |")
    out.append("")
    return out


def ordering_shares(results: list[PlantResult], test: Callable[[dict[str, float]], bool]) -> tuple[float, list[float]]:
    """(share of plants where ``test`` holds on every cell, the share per cell in robot, joint order)."""
    if not results:
        return 0.0, []
    holds = []
    for r in results:
        row = []
        for robot in sorted(r.mse):
            joints = len(next(iter(r.mse[robot].values())))
            for j in range(joints):
                row.append(bool(test({c: v[j] for c, v in r.mse[robot].items()})))
        holds.append(row)
    array = np.asarray(holds)
    return float(array.all(axis=1).mean()), list(array.mean(axis=0))
