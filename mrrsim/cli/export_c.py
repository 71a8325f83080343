"""``mrrsim export-c``: a controller of an experiment config as a C99 library for a robot."""

from __future__ import annotations

from pathlib import Path

from mrrsim.cli.base import Command, overrides_option
from mrrsim.cli.errors import FILES


class ExportC(Command):
    """Write one controller of an experiment config, for one robot, as a C99 library."""

    name = "export-c"
    help = "write a controller of an experiment config as a C99 library for a robot"
    failures = FILES

    def add_arguments(self, parser):
        parser.add_argument("config", help="experiment YAML, e.g. configs/paper.yaml or a tuning's best.yaml")
        parser.add_argument("--controller", required=True, help="the controller's name")
        parser.add_argument("--robot", required=True, help="the robot's name (its joints, torque limits)")
        parser.add_argument("--out", required=True, help="directory for controller.h, controller.c, harness.c, Makefile")
        parser.add_argument(
            "--precision", choices=("double", "float"), default="double", help="real type (default double)"
        )
        parser.add_argument(
            "--inputs",
            help="a run's recording (.mcap or .parquet): its encoder angles written as the harness's inputs.csv",
        )
        overrides_option(parser)

    def run(self, args):
        from mrrsim.config import load_experiment
        from mrrsim.control.export_c import write_inputs
        from mrrsim.experiment.c_export import export_c, robot_joints
        from mrrsim.identify.logs import read_log

        config = load_experiment(args.config, args.set, args.plugin)
        files = export_c(config, args.config, args.controller, args.robot, Path(args.out), args.precision)
        if args.inputs:  # a run's recorded encoder angles, as the harness reads them
            log = read_log(Path(args.inputs), robot_joints(config, args.robot))
            files.append(write_inputs(log.t, log.q, Path(args.out) / "inputs.csv"))
        print(f"wrote {args.out}: " + ", ".join(p.name for p in files))
        if args.inputs:
            print(f"build and run the harness: make -C {args.out} harness && {args.out}/harness < {args.out}/inputs.csv")
        else:  # no inputs.csv was written: say what the harness reads and how to make it
            print(
                f"build the harness: make -C {args.out} harness; it reads a line t,q_1,…,q_J per tick on stdin (t in s, q in rad) "
                f"(--inputs RECORDING writes them from a run's .mcap or .parquet as {args.out}/inputs.csv)"
            )
        return 0
