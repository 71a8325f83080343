"""``mrrsim validate``: check a config of any kind without running it."""

from __future__ import annotations

from pathlib import Path

from mrrsim.cli.base import Command, overrides_option, warn


def _experiment(args) -> tuple[str, list[str]]:
    from mrrsim.config import load_experiment
    from mrrsim.experiment.suite import plan

    config = load_experiment(args.config, args.set, args.plugin)
    plan(config)  # builds the robots and controllers, so that errors pydantic cannot see show too
    return (
        f"{len(config.robots)} robot(s) × {len(config.controllers)} controller(s), {config.sim.duration:g} s at "
        f"{1 / config.sim.control_period:g} Hz control, {config.sim.physics_dt * 1e3:g} ms physics"
    ), []


def _sweep(args) -> tuple[str, list[str]]:
    from mrrsim.sweep import points
    from mrrsim.sweep.run import load_sweep

    sweep = load_sweep(args.config, args.set, args.plugin)
    every = points(sweep, Path(args.config).parent)  # every point validated as an experiment
    return f"{len(every)} points over {len(sweep.axes)} axis(es)", []


def _tune(args) -> tuple[str, list[str]]:
    from mrrsim.tune.engine import Setup
    from mrrsim.tune.run import load_tune

    tune = load_tune(args.config, args.set, args.plugin)
    setup = Setup(tune, Path(args.config).parent)  # every start validated on every training run
    return (
        f"{len(tune.controllers)} controller(s) tuned, budget {tune.budget} each, {len(setup.training)} training and "
        f"{len(setup.held_out)} held-out run(s) per controller"
    ), tune.warnings()


def _stability(args) -> tuple[str, list[str]]:
    from mrrsim.config import read_with_overrides
    from mrrsim.stability.cases import validate_case

    case, _ = validate_case(*read_with_overrides(args.config, args.set, args.plugin))
    return f"stability case {case.name} of kind {case.kind}", []


def _robustness(args) -> tuple[str, list[str]]:
    from mrrsim.config import read_with_overrides, validate
    from mrrsim.config.robustness import example_schema

    data, source = read_with_overrides(args.config, args.set, args.plugin)
    schema = example_schema(data)
    return f"{schema.__name__} {validate(data, schema, source).name}", []


def _identify(args) -> tuple[str, list[str]]:
    from mrrsim.config.identify import load_identify
    from mrrsim.identify.run import prepare

    config = load_identify(args.config, args.plugin)
    _, bounds, paths = prepare(config, Path(args.config).resolve().parent)  # the keys and the recordings are there
    return f"{len(bounds)} parameter(s) from {len(paths)} recording(s)", []


def _calibrate(args) -> tuple[str, list[str]]:
    from mrrsim.tune.calibrate import load_calibrate
    from mrrsim.tune.engine import Setup

    config = load_calibrate(args.config, args.set, args.plugin)
    Setup(config, Path(args.config).parent)  # every variant's start validated
    protocol = config.protocol
    return (
        f"{len(config.controllers)} variant(s), budget {config.budget} each, then up to {config.sample.rounds} "
        f"round(s) of {config.sample.points} box samples; protocol: "
        + (f"{protocol.plants} plants × {protocol.budget} evaluations" if protocol else "none")
    ), []


CHECKS = {
    "experiment": _experiment,
    "sweep": _sweep,
    "tune": _tune,
    "calibrate": _calibrate,
    "stability": _stability,
    "robustness": _robustness,
    "identify": _identify,
}


class Validate(Command):
    """Check a config of any kind (told by its keys, or --kind) without running it."""

    name = "validate"
    help = "check a config of any kind (experiment, sweep, tune, ...) without running it"

    def add_arguments(self, parser):
        from mrrsim.config.kinds import KINDS

        parser.add_argument("config", help="experiment YAML, e.g. configs/paper.yaml; or any other config")
        overrides_option(parser)
        parser.add_argument("--kind", choices=KINDS, help="the config's kind (default: told by its keys)")

    def run(self, args):
        from mrrsim.config import ConfigError, read_yaml
        from mrrsim.config.kinds import config_kind

        kind = args.kind or config_kind(read_yaml(args.config))
        if kind is None:
            raise ConfigError(
                f"{args.config}: cannot tell which kind of config this is from its keys (an experiment has robots: "
                f"and controllers:, a sweep axes:, a tuning study budget:, an identification recordings:, a "
                f"robustness example function: or plant:, a stability case kind:; a robot is checked by mrrsim model); pass --kind"
            )
        summary, warnings = CHECKS[kind](args)
        print(f"{args.config}: valid {kind} config: {summary}")
        for warning in warnings:
            warn(warning)
        return 0
