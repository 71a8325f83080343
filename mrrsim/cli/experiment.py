"""``mrrsim run``: an experiment suite, its tables and where it wrote."""

from __future__ import annotations

import sys
from pathlib import Path

from mrrsim.cli.base import Command, controllers_option, load_experiment, names, overrides_option, warn
from mrrsim.cli.errors import RUN


class Run(Command):
    """Run an experiment suite (:func:`mrrsim.experiment.run`), print its tables and where it wrote.

    Exit codes beside the failures': 130 when stopped (Ctrl-C), 3 when a recording or result was
    lost (the tables still hold the metrics), 1 when a run failed.
    """

    name = "run"
    help = "run an experiment config and print Tables 4.3/4.4"
    failures = RUN

    def add_arguments(self, parser):
        parser.add_argument("config", help="experiment YAML, e.g. configs/paper.yaml")
        overrides_option(parser)
        parser.add_argument("--robots", type=names, metavar="NAME,…", help="run only these robots (by label)")
        controllers_option(parser, "run only these controllers (by name; the baseline runs too)")
        parser.add_argument("--logs", default="logs", help="directory that receives the run directory (default logs)")
        parser.add_argument("--quiet", action="store_true", help="no progress bar")
        parser.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
        parser.add_argument("--no-record", action="store_true", help="skip every recording (record.sinks)")

    def run(self, args):
        from mrrsim.config.kinds import CONFIG_KINDS, resolve

        run = resolve(CONFIG_KINDS["experiment"].driver)
        config = load_experiment(args)
        outcome = run(config, Path(args.logs), not args.no_record, not args.no_figures, not args.quiet)
        if outcome.stopped is not None:
            print(
                f"\nmrrsim run: {outcome.stopped}; partial recordings and results in {outcome.directory}",
                file=sys.stderr,
            )
            return 130
        print(outcome.table)
        for r in outcome.failed:
            print(f"FAILED {r.robot} / {r.controller}: {r.failure}", file=sys.stderr)
        for r in (r for r in outcome.results if r.metrics is not None and r.metrics.saturated):
            share = max(r.metrics.saturation)
            warn(f"{r.robot} / {r.controller} sat at its torque limit on up to {100 * share:.1f} % of the window's ticks (the table's †)")
        made = [f"{len(outcome.figures)} figures"] if outcome.figures else []
        made += [f"{len(outcome.recordings)} recordings"] if outcome.recordings else []
        print(f"\nwrote {outcome.directory}" + (f" ({', '.join(made)})" if made else ""))
        for note in outcome.lost:
            print(f"mrrsim run: INCOMPLETE OUTPUT: {note}", file=sys.stderr)
        if outcome.lost:
            print("mrrsim run: the simulation ran to its end and the tables above hold its metrics", file=sys.stderr)
            return 3
        return 1 if outcome.failed else 0
