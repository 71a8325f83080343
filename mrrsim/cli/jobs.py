"""The resumable jobs on the sweep executor: ``mrrsim sweep``, ``tune`` and ``calibrate``."""

from __future__ import annotations

from pathlib import Path

from mrrsim.cli.base import Command, controllers_option, error, overrides_option, positive_int, warn
from mrrsim.cli.errors import JOB


class Job(Command):
    """A resumable job: its options (--out, --workers, --scheduler, --quiet, --set, --plugin), and
    the call of its driver on the executor they name."""

    failures = JOB
    config_help: str
    """The CONFIG argument's help."""
    default_out: str
    """The default output directory, as ``--help`` says it."""
    verb: str
    """What the workers do (``run``, ``evaluate``), for ``--help``."""
    what: str
    """What ``--set`` overrides a key of (``sweep``, ``tuning``)."""

    def add_arguments(self, parser):
        parser.add_argument("config", help=self.config_help)
        parser.add_argument("--out", help=f"output directory (default {self.default_out}; re-running resumes)")
        parser.add_argument(
            "--workers", type=positive_int, help=f"{self.verb} on a Dask LocalCluster of N worker processes"
        )
        parser.add_argument(
            "--scheduler",
            help=f"{self.verb} on the Dask cluster at tcp://HOST:PORT (default: $DASK_SCHEDULER_ADDRESS if set)",
        )
        parser.add_argument("--quiet", action="store_true", help="no progress bar")
        self.add_job_arguments(parser)
        overrides_option(parser, self.what)

    def add_job_arguments(self, parser) -> None:
        """The job's own arguments, between the executor's and ``--set``.

        Parameters
        ----------
        parser
            The command's subparser.
        """

    def start(self, args, **options):
        """Run the driver of the config kind named as this command (``run_sweep``, ``run_tune``, …;
        :data:`mrrsim.config.kinds.CONFIG_KINDS`) on the arguments' config and executor: its
        outcome, or 2 for --workers with --scheduler.

        Parameters
        ----------
        args
            The parsed arguments.
        **options
            The driver's own keywords.
        """
        from mrrsim.config.kinds import CONFIG_KINDS, resolve

        if args.workers is not None and args.scheduler is not None:
            error(self.name, "give --workers or --scheduler, not both")
            return 2
        return resolve(CONFIG_KINDS[self.name].driver)(
            args.config,
            args.set,
            Path(args.out) if args.out else None,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.quiet,
            plugins=args.plugin,
            **options,
        )


def _wrote(outcome) -> str:
    return f"{outcome.evaluated} experiments simulated now; wrote {outcome.directory}: " + ", ".join(
        str(p.relative_to(outcome.directory)) for p in outcome.files
    )


class Sweep(Job):
    """Run or resume a sweep; print where its table and figures went."""

    name = "sweep"
    help = "run or resume a parameter sweep or Monte-Carlo study"
    kept = "the finished points are stored"
    config_help, default_out, verb, what = "sweep YAML, e.g. configs/sweeps/mn_grid.yaml", "logs/sweeps/<name>", "run", "sweep"

    def add_job_arguments(self, parser):
        parser.add_argument("--retry-failed", action="store_true", help="run the stored failed points again")

    def run(self, args):
        outcome = self.start(args, retry_failed=args.retry_failed)
        if isinstance(outcome, int):
            return outcome
        print(
            f"{outcome.points} points: {outcome.ran} run, {outcome.skipped} already stored, {outcome.failed} failed\n"
            f"wrote {outcome.directory}: " + ", ".join(p.name for p in outcome.files)
        )
        return 0


class Tune(Job):
    """Run or resume a tuning study; print the fairness rule, the training table and the outputs."""

    name = "tune"
    help = "tune controllers with equal budgets, then compare them on held-out conditions"
    kept = "every finished evaluation is stored (the study's journal and points/)"
    config_help, default_out, verb, what = "tuning YAML, e.g. configs/tune/paper.yaml", "logs/tune/<name>", "evaluate", "tuning"

    def add_job_arguments(self, parser):
        parser.add_argument(
            "--storage",
            help="an Optuna RDB URL (e.g. postgresql://…, sqlite:///shared.db) that several drivers share; results "
            "are then not bit-reproducible (default: OUT/study.journal, Optuna's journal file, one driver)",
        )
        controllers_option(parser, "tune only these of the tuning config's controllers (by name or label)")

    def run(self, args):
        from mrrsim.tune.report import training_table

        options = {"storage": args.storage, "controllers": args.controllers or [], "on_warning": warn}
        outcome = self.start(args, **options)
        if isinstance(outcome, int):
            return outcome
        print(f"{outcome.fairness}\n\n{training_table(outcome.summaries)}\n")
        print(_wrote(outcome))
        return 0


class Calibrate(Job):
    """Run or resume a calibration; print where the set and the protocol's tables went."""

    name = "calibrate"
    help = (
        "find every plant whose runs reach printed targets (a set, mapped by quasi-random samples), then run "
        "a protocol on a spread of them"
    )
    kept = "every finished evaluation is stored (the journal and points/)"
    config_help = "calibration YAML, e.g. configs/calibrate/thesis_plant.yaml"
    default_out, verb, what = "logs/calibrate/<name>", "evaluate", "calibration"

    def run(self, args):
        outcome = self.start(args)
        if isinstance(outcome, int):
            return outcome
        for m in outcome.maps:
            mine = [p for p in outcome.plants if p.variant == m.variant]
            bounds = f"; touches the space's bounds: {', '.join(m.touches_bound)}" if m.touches_bound else ""
            print(
                f"{m.variant}: {sum(p.accepted for p in mine)} accepted of {len(mine)} plants evaluated, "
                f"{m.regions} region(s)" + bounds
            )
        print(_wrote(outcome))
        return 0
