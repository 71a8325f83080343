"""What a run leaves behind: results.json (metrics, PIm, window, baseline, provenance) and figures."""

from __future__ import annotations

import itertools
from pathlib import Path
from collections.abc import Sequence
from typing import Any, Mapping

import numpy as np
from pydantic import ValidationError

from mrrsim.analysis import Metrics, Window, pim
from mrrsim.analysis.beside_thesis import cells, claims, finished_mse
from mrrsim.analysis.streaming import IntervalMetrics, StreamingMetrics
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.suite import RunResult, robot_labels
from mrrsim.experiment.thesis_world import thesis_robots
from mrrsim.sim import Trace
from mrrsim.record import provenance, slug
from mrrsim.record.reader import read_run


def results_document(
    config: ExperimentConfig,
    results: list[RunResult],
    complete: bool = True,
    unfinished: Mapping[tuple[str, str], dict[str, Any]] | None = None,
    provenance_record: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """results.json: every run's metrics and PIm, in config order.

    A suite that has not finished (a checkpoint, an interruption) passes ``complete=False`` and,
    for each (robot, controller) without a result, what to say of it (``failure``: why it did not
    finish; ``partial``: its metrics so far); those runs appear as failed. ``provenance_record``
    defaults to :func:`~mrrsim.record.provenance` now.

    Where the run is the thesis's (:func:`~mrrsim.experiment.thesis_world.thesis_robots`), each run
    of a thesis's robot carries ``thesis``: per joint the printed MSE, ours ÷ it, the predicted
    range and whether ours is inside it; and ``claims`` marks the thesis's claims per cell
    (:mod:`mrrsim.analysis.beside_thesis`)."""
    own = thesis_robots(config)
    document = {
        "name": config.name,
        "complete": complete,
        "window_s": [config.window.start, config.window.end],
        "baseline": config.baseline,
        "units": {"mse": "deg^2", "error": "deg", "torque": "N*m (joint side)"},
        "provenance": provenance(config.seed) if provenance_record is None else provenance_record,
        "runs": run_entries(config, results, unfinished),
    }
    if own:
        mse = finished_mse(results)
        labels = [robot for robot in robot_labels(config) if robot in own]
        beside: dict[tuple[str, str], list] = {}
        for robot in labels:
            for cell in cells(mse, robot):
                beside.setdefault((robot, cell.controller), []).append(cell.as_dict())
        for entry in document["runs"]:
            found = beside.get((entry["robot"], entry["controller"]))
            if found:
                entry["thesis"] = {key: [c[key] for c in found] for key in found[0]}
        document["claims"] = claims(mse, labels)
    return document


def run_entries(
    config: ExperimentConfig,
    results: list[RunResult],
    unfinished: Mapping[tuple[str, str], dict[str, Any]] | None = None,
) -> list[dict[str, Any]]:
    """results.json's ``runs``: each run's metrics, PIm against the baseline, or failure; a run
    without a result but in ``unfinished`` gets that entry, marked failed."""
    baselines = {r.robot: r.metrics for r in results if r.controller == config.baseline and r.metrics is not None}
    by_key = {(r.robot, r.controller): r for r in results}
    runs = []
    for robot, controller in itertools.product(robot_labels(config), (c.name for c in config.controllers)):
        r = by_key.get((robot, controller))
        if r is None:
            entry = (unfinished or {}).get((robot, controller))
            if entry is not None:
                runs.append({"robot": robot, "controller": controller, "failed": True, **entry})
            continue
        runs.append(run_entry(r, baselines.get(r.robot) if r.controller != config.baseline else None))
    return runs


def run_entry(r: RunResult, baseline: Metrics | None = None) -> dict[str, Any]:
    """One run's entry: failed or not, why, its metrics, PIm against ``baseline``, its intervals."""
    entry: dict[str, Any] = {"robot": r.robot, "controller": r.controller, "failed": r.failure is not None}
    if r.failure is not None:
        entry["failure"] = r.failure
    if r.metrics is not None:
        entry.update(r.metrics.as_dict())
        if baseline is not None:
            entry["pim_percent"] = pim(baseline.mse_deg2, r.metrics.mse_deg2).tolist()
    if r.intervals is not None:
        entry["intervals"] = r.intervals.as_dict()
    return entry


def write_run_figures(config: ExperimentConfig, results: list[RunResult], directory: Path) -> list[Path]:
    """The thesis's figures (efforts, errors, Θ(t)) for every robot of the suite, into ``directory``."""
    # matplotlib only when figures are drawn: imported with mrrsim.experiment, its objects made
    # every later full garbage collection slower (one such pass of ~60 ms per paper suite run).
    from mrrsim.record.figures import write_figures

    effort_groups: dict[str, list[str]] = {}
    for c in config.controllers:
        if c.effort_group is not None:
            effort_groups.setdefault(c.effort_group, []).append(c.name)
    varying = {c.name for c in config.controllers if c.adapts}
    paths = []
    for robot in dict.fromkeys(r.robot for r in results):
        rows = [r for r in results if r.robot == robot and len(r.trace)]
        if not rows:
            continue
        t = max((r.trace.t for r in rows), key=len)
        paths += write_figures(
            directory,
            robot,
            t,
            {r.controller: r.trace.tau for r in rows},
            {r.controller: np.degrees(r.trace.e) for r in rows},
            effort_groups,
            config.baseline,
            {r.controller: r.trace.controller["theta"] for r in rows if r.controller in varying},
            also=vector_suffixes(config),
            compensation={r.controller: r.trace.controller["u_e"] for r in rows if "u_e" in r.trace.controller},
        )
    entries = [
        {"robot": r.robot, "controller": r.controller, "intervals": r.intervals.as_dict()}
        for r in results
        if r.intervals is not None
    ]
    return paths + drift_figures(entries, directory, also=vector_suffixes(config))


def vector_suffixes(config: ExperimentConfig) -> tuple[str, ...]:
    """The file suffixes of the vector formats the config asks for beside each PNG."""
    return tuple(f".{kind}" for kind in config.record.extra_figure_formats)


#: The per-interval series of results.json's ``intervals`` that drift figures and tables show.
INTERVAL_SERIES = (("mse_deg2", "MSE (deg²)"), ("rms_torque_nm", "RMS τ (N·m)"), ("max_theta_drift", "max |Θ − Θ₀|"))


def drift_figures(
    runs: list[dict[str, Any]], directory: Path, prefix: str = "drift", label: str = "", also: Sequence[str] = ()
) -> list[Path]:
    """For each robot whose runs (results.json entries) span more than one metrics interval:
    MSE, RMS τ and max |Θ − Θ₀| per interval, as ``<prefix>_<robot>.png`` (and the ``also``
    vector formats); ``label`` joins the title."""
    from mrrsim.record.figures import drift_figure

    paths = []
    for robot in dict.fromkeys(r["robot"] for r in runs):
        mine = [r for r in runs if r["robot"] == robot and r.get("intervals") and any(r["intervals"]["samples"])]
        if not mine or max(len(r["intervals"]["start_s"]) for r in mine) < 2:
            continue
        longest = max((r["intervals"] for r in mine), key=lambda m: len(m["start_s"]))
        curves = {
            r["controller"]: {
                name: np.array(r["intervals"][key]) for key, name in INTERVAL_SERIES if key in r["intervals"]
            }
            for r in mine
        }
        minutes = (np.array(longest["start_s"]) + longest["length_s"] / 2) / 60.0
        title = f"{robot}{label}: drift per {longest['length_s']:g} s interval"
        path = directory / f"{prefix}_{slug(robot)}.png"
        paths.append(drift_figure(path, minutes, curves, title, frozenset({"MSE (deg²)"}), also))
    return paths


def _intervals(config: ExperimentConfig, controller: str, trace: Trace) -> IntervalMetrics:
    """The per-interval metrics of a whole trace read back from a recording."""
    cfg = next(c for c in config.controllers if c.name == controller)
    theta0 = cfg.theta0 if "theta" in trace.controller else None
    window = Window(config.window.start, config.window.end)
    m = StreamingMetrics(trace.q.shape[1], window, config.window.interval, theta0)
    m.add(trace)
    return m.intervals()


def redraw_figures(recordings: list[Path], directory: Path) -> tuple[list[Path], int, list[str], list[str]]:
    """A run's figures drawn again from its MCAP recordings alone, into ``directory``: (the
    figures, how many recordings were read, "robot / controller" of those that are incomplete,
    and for each file torn by a killed run how far it was read). A recording that cannot be read,
    or whose config does not validate, raises ValueError."""
    try:
        runs = [read_run(p) for p in recordings]
        config = ExperimentConfig.model_validate(runs[0].config)
    except ValidationError as err:
        raise ValueError(str(err)) from None
    pairs = itertools.product(robot_labels(config), (c.name for c in config.controllers))
    order = {pair: i for i, pair in enumerate(pairs)}  # config order, as mrrsim run drew them
    torn = [
        f"{p.name} has no summary (a killed run?): read up to t = {r.until:.2f} s, its last complete chunk"
        for p, r in zip(recordings, runs)
        if r.torn
    ]
    runs.sort(key=lambda r: order.get((r.robot, r.controller), len(order)))
    results = [
        RunResult(r.robot, r.controller, r.trace, None, r.trace.failure, _intervals(config, r.controller, r.trace))
        for r in runs
    ]
    directory.mkdir(parents=True, exist_ok=True)
    figures = write_run_figures(config, results, directory)
    incomplete = [f"{r.robot} / {r.controller}" for r in runs if not r.complete]
    return figures, len(runs), incomplete, torn
