"""The analyses of Chapters 3 and 5: ``mrrsim stability`` and ``mrrsim robustness``."""

from __future__ import annotations

from pathlib import Path

from mrrsim.cli.base import Command, load_experiment, overrides_option


class Stability(Command):
    """Analyse a stability case of Chapter 3: print its tables beside the thesis's, draw its plots."""

    name = "stability"
    help = "LMI stability analysis of a Chapter 3 case"

    def add_arguments(self, parser):
        parser.add_argument(
            "config", help="stability YAML, e.g. configs/stability/case_a.yaml (with --uub: experiment YAML)"
        )
        overrides_option(parser)
        parser.add_argument("--logs", default="logs", help="directory that receives the report directory")
        parser.add_argument(
            "--uub",
            action="store_true",
            help="CONFIG is an experiment config: evaluate Chapter 4's UUB condition (4.47)-(4.49)",
        )
        parser.add_argument(
            "--epsilon",
            type=float,
            default=None,
            help="ε_N of (4.48) for --uub, N·m (default: measured along the baseline's run, without and with u_e)",
        )

    def run(self, args):
        from mrrsim.config import read_with_overrides
        from mrrsim.config.kinds import CONFIG_KINDS, resolve
        from mrrsim.record import new_run_dir
        from mrrsim.stability.cases import write_case

        if args.uub:
            from mrrsim.experiment.uub import experiment_uub, uub_text

            print(uub_text(experiment_uub(load_experiment(args), args.epsilon)))
            return 0
        name, result = resolve(CONFIG_KINDS[self.name].driver)(*read_with_overrides(args.config, args.set, args.plugin))
        directory = new_run_dir(Path(args.logs), f"stability-{name}")
        plots = write_case(result, directory)
        print(result.markdown())
        print(f"\nwrote {directory} ({len(plots)} figures)")
        return 0


class Robustness(Command):
    """Run a robustness example of Chapter 5 and print its table beside the thesis's."""

    name = "robustness"
    help = "robustness analysis and design of a Chapter 5 example"

    def add_arguments(self, parser):
        parser.add_argument("config", help="robustness YAML, e.g. configs/robustness/example_1a.yaml")
        overrides_option(parser)
        parser.add_argument(
            "--figures", metavar="DIR", help="also draw the allowances (and plant responses) into DIR"
        )

    def run(self, args):
        from mrrsim.config.kinds import CONFIG_KINDS, load_config, resolve

        example = load_config(self.name, args.config, args.set, args.plugin)
        result = resolve(CONFIG_KINDS[self.name].driver)(example)
        if args.figures is not None:
            figures = Path(args.figures)
            figures.mkdir(parents=True, exist_ok=True)
            result.plot(figures)
        print(result.markdown())
        return 0
