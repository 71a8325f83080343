"""The fuzzy systems' commands: ``fuzzy-demo``, ``fis`` and ``export-fis``."""

from __future__ import annotations

import argparse

from mrrsim.cli.base import Command, overrides_option
from mrrsim.cli.errors import FILES
from mrrsim.fuzzy import ENGINES


def _grid_points(text: str) -> int:
    value = int(text)
    if value < 2:
        raise argparse.ArgumentTypeError("--points must be at least 2")
    return value


def _point(text: str) -> list[float]:
    try:
        return [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a list of numbers: {text!r}") from None


class FuzzyDemo(Command):
    """Print the 9-rule MacVicar-Whelan controller's output surface u(e_n, ė_n)."""

    name = "fuzzy-demo"
    help = "print the 9-rule controller's output surface"

    def add_arguments(self, parser):
        parser.add_argument("--engine", choices=sorted(ENGINES), default="tsk5", help="inference engine (default tsk5)")
        parser.add_argument("--kind", choices=("it2", "t1"), default="it2", help="type of the antecedent sets")
        parser.add_argument("--m", type=float, default=0.5, help="lower-term weight of tsk4/tsk5 (default 0.5)")
        parser.add_argument("--n", type=float, default=0.5, help="upper-term weight of tsk4/tsk5 (default 0.5)")
        parser.add_argument("--q", type=float, default=0.5, help="weight q of tsk2/tsk3 (default 0.5)")
        parser.add_argument(
            "--points", type=_grid_points, default=9, help="grid points per axis on [-1, 1] (default 9)"
        )

    def run(self, args):
        import numpy as np

        from mrrsim.fuzzy import FuzzySystem, macvicar_whelan_rule_base

        kind = "t1" if args.engine == "t1" else args.kind
        supplied = {"m": args.m, "n": args.n, "q": args.q}
        params = {p: supplied[p] for p in ENGINES[args.engine].params}
        system = FuzzySystem(macvicar_whelan_rule_base(kind), args.engine, **params)
        grid = np.linspace(-1.0, 1.0, args.points)
        e, e_dot = np.meshgrid(grid, grid)  # rows: ė_n, columns: e_n, as in Table 4.1
        u = np.round(system.evaluate(np.stack([e, e_dot], axis=-1)), 3) + 0.0  # no "-0.000"
        shown = ", ".join(f"{k} = {v:g}" for k, v in params.items())
        print(
            f"9-rule {kind.upper()} TSK controller (Tables 4.1-4.2), engine {args.engine}"
            + (f", {shown}" if shown else "")
        )
        print("u(e_n, e_dot_n): rows e_dot_n, columns e_n")
        print("e_dot \\ e " + "".join(f"{v:8.2f}" for v in grid))
        for value, row in zip(grid, u):
            print(f"{value:9.2f} " + "".join(f"{v:8.3f}" for v in row))
        return 0


class Fis(Command):
    """Load a .fis or FML file: print the system, and its output at each --at point."""

    name = "fis"
    help = "load a MATLAB .fis or IEEE 1855 FML file: print it, evaluate it"
    failures = FILES

    def add_arguments(self, parser):
        parser.add_argument("file", help="a .fis file (type-1 or interval type-2 Sugeno), or .xml/.fml (type-1 TSK FML)")
        parser.add_argument(
            "--at", action="append", default=[], type=_point, metavar="X1,X2,…", help="an input to evaluate (repeatable)"
        )

    def run(self, args):
        import numpy as np

        from mrrsim.fuzzy.io import read_system

        system = read_system(args.file)
        print(system.summary())
        for point in args.at:
            print(f"y({', '.join(f'{v:g}' for v in point)}) = {system.evaluate(np.array(point)):.12g}")
        return 0


class ExportFis(Command):
    """Write a fuzzy controller of an experiment config (e.g. a tuning's best.yaml) to .fis or FML."""

    name = "export-fis"
    help = "write a fuzzy controller of an experiment config (e.g. best.yaml) to .fis or FML"
    failures = FILES

    def add_arguments(self, parser):
        parser.add_argument("config", help="experiment YAML, e.g. logs/tune/<name>/best.yaml")
        parser.add_argument("--controller", required=True, help="the controller's name")
        parser.add_argument("--out", help="the file to write, .fis or .xml (default <controller>.fis)")
        overrides_option(parser)

    def run(self, args):
        from mrrsim.config import load_experiment
        from mrrsim.experiment.rule_export import export_controller, file_stem

        config = load_experiment(args.config, args.set, args.plugin)
        path = export_controller(config, args.controller, args.out or f"{file_stem(args.controller)}.fis")
        print(f"wrote {path}")
        return 0
