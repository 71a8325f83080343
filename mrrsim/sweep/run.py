"""``mrrsim sweep``: expand a sweep config, skip the points already stored, run the rest
in-process or on Dask, then write the results table, summary and figures.

Output directory (``logs/sweeps/<name>/`` unless given): ``sweep.yaml`` (the sweep as run),
``points/<key>.json`` (one per point, written as it finishes), ``results.csv``,
``results.parquet``, ``summary.md``, the figures, and Dask's scratch files under
``dask-scratch/``. Re-running the same sweep into the same directory resumes it.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import dataclasses
import logging
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Sequence


from mrrsim.config.kinds import load_config
from mrrsim.progress import progress_bar
from mrrsim.sweep.job import start_job
from mrrsim.config.sweep import SweepConfig
from mrrsim.sweep.execute import InlineExecutor, execute
from mrrsim.sweep.plots import plot
from mrrsim.sweep.points import points
from mrrsim.sweep.store import PointStore
from mrrsim.sweep.table import rows, summary, write_tables


@dataclasses.dataclass(frozen=True)
class SweepOutcome:
    """What :func:`run_sweep` did: where it wrote, how many points ran, were found stored or failed."""

    directory: Path
    """The sweep's directory."""
    points: int
    """The sweep's points."""
    ran: int
    """Points simulated by this call."""
    skipped: int
    """Points found stored."""
    failed: int
    """Failed points among all the sweep's points (stored ones included)."""
    files: list[Path]
    """The tables, summary and figures written."""


@contextlib.contextmanager
def dask_executor(workers: int | None, scheduler: str | None, scratch: Path) -> Iterator[tuple[cf.Executor, int]]:
    """A Dask executor and its worker count: a new LocalCluster of ``workers`` single-threaded
    worker processes, or the running cluster at ``scheduler``; scratch files under ``scratch``."""
    import dask
    from distributed import Client, LocalCluster

    scratch.mkdir(parents=True, exist_ok=True)
    logging.getLogger("distributed").setLevel(logging.WARNING)  # its INFO lines would bury the progress bar
    with dask.config.set({"temporary-directory": str(scratch)}):
        with contextlib.ExitStack() as stack:
            if scheduler is not None:
                client = stack.enter_context(Client(scheduler))
            else:
                cluster = stack.enter_context(
                    LocalCluster(
                        n_workers=workers,
                        threads_per_worker=1,
                        processes=True,
                        local_directory=str(scratch),
                        dashboard_address=None,
                        silence_logs=logging.WARNING,
                    )
                )
                client = stack.enter_context(Client(cluster))
            n = max(1, sum(w["nthreads"] for w in client.scheduler_info()["workers"].values()))
            yield client.get_executor(), n


@contextlib.contextmanager
def executor_for(
    workers: int | None, scheduler: str | None, scratch: Path
) -> Iterator[tuple[cf.Executor, int, int | None]]:
    """The executor a sweep or study runs on, its task slots and physics threads per task: Dask
    (a new LocalCluster of ``workers``, the cluster at ``scheduler``, or at
    ``DASK_SCHEDULER_ADDRESS`` when neither is given), one physics thread per single-threaded
    worker; else in-process, with the configs' ``sim.threads``."""
    scheduler = scheduler or (None if workers else os.environ.get("DASK_SCHEDULER_ADDRESS"))
    if workers or scheduler:
        with dask_executor(workers, scheduler, scratch) as (executor, slots):
            yield executor, slots, 1
    else:
        yield InlineExecutor(), 1, None


def load_sweep(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> SweepConfig:
    """The sweep config at ``path`` with ``--set`` overrides and ``--plugin`` names, validated.

    Parameters
    ----------
    path
        The sweep config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    """
    return load_config("sweep", path, overrides, plugins)


def check_sweep(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check: every point validated as an experiment; a summary line."""
    sweep = load_sweep(path, overrides, plugins)
    every = points(sweep, Path(path).parent)
    return f"{len(every)} points over {len(sweep.axes)} axis(es)", []


def run_sweep(
    path: str | Path,
    overrides: list[str] = (),
    out: Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    retry_failed: bool = False,
    progress: bool = True,
    plugins: Sequence[str] = (),
) -> SweepOutcome:
    """Run (or resume) the sweep at ``path``. ``workers`` starts a Dask LocalCluster,
    ``scheduler`` (or ``DASK_SCHEDULER_ADDRESS``) joins a running one; neither: in-process.
    ``plugins`` as ``--plugin`` (a resume loads the saved ``sweep.yaml``'s plugins by itself).

    Parameters
    ----------
    path
        The sweep config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    out
        The output directory; None: ``logs/sweeps/<name>``. Running again resumes there.
    workers
        Run on a Dask LocalCluster of this many worker processes.
    scheduler
        Run on the running Dask cluster at this address.
    retry_failed
        Run the stored failed points again.
    progress
        Show a progress bar.
    plugins
        As ``--plugin``: modules or ``.py`` files loaded first.
    """
    path = Path(path)
    job = start_job("sweep", path, overrides, plugins, out, lambda sweep: points(sweep, path.parent))
    sweep, directory, every = job.config, job.directory, job.prepared
    store = PointStore(directory / "points")

    stored = {p.key: store.load(p.key) for p in every}
    todo = [p for p in every if stored[p.key] is None or (retry_failed and stored[p.key]["status"] == "failed")]
    with contextlib.ExitStack() as stack:
        executor, slots, threads = stack.enter_context(executor_for(workers, scheduler, directory / "dask-scratch"))
        bar = stack.enter_context(
            progress_bar(total=len(every), initial=len(every) - len(todo), unit="point", desc=sweep.name, disable=not progress)
        )
        failed = sum(r is not None and r["status"] == "failed" for r in stored.values())
        bar.set_postfix(failed=failed)

        def tick(record: dict[str, Any]) -> None:  # a point's record, as just written to the store
            nonlocal failed
            if stored[record["key"]] is not None:  # a retried failure
                failed -= stored[record["key"]]["status"] == "failed"
            stored[record["key"]] = record
            failed += record["status"] == "failed"
            bar.update()
            bar.set_postfix(failed=failed)

        if todo:
            execute(todo, store, sweep.batch_points, executor, slots, threads, on_point=tick)

    records = [stored[p.key] for p in every]
    table = rows([r for r in records if r is not None], [a.name for a in sweep.axes])
    files = list(write_tables(table, directory))
    text = f"# {sweep.name}\n\n{summary(table)}\n"
    (directory / "summary.md").write_text(text)
    files.append(directory / "summary.md")
    for spec in sweep.plots:
        files += plot(spec, table, directory, sweep.name)
    return SweepOutcome(directory, len(every), len(todo), len(every) - len(todo), failed, files)
