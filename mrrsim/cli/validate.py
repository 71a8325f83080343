"""``mrrsim validate``: check a config of any kind without running it."""

from __future__ import annotations

from mrrsim.cli.base import Command, overrides_option, warn


class Validate(Command):
    """Check a config of any kind (told by its keys, or --kind) without running it: the kind's
    own check (:data:`mrrsim.config.kinds.CONFIG_KINDS`), which builds what it would run."""

    name = "validate"
    help = "check a config of any kind (experiment, sweep, tune, ...) without running it"

    def add_arguments(self, parser):
        from mrrsim.config.kinds import CONFIG_KINDS

        parser.add_argument("config", help="experiment YAML, e.g. configs/paper.yaml; or any other config")
        overrides_option(parser)
        parser.add_argument("--kind", choices=list(CONFIG_KINDS), help="the config's kind (default: told by its keys)")

    def run(self, args):
        from mrrsim.config import ConfigError, read_yaml
        from mrrsim.config.kinds import CONFIG_KINDS, config_kind, resolve, undetected

        kind = args.kind or config_kind(read_yaml(args.config))
        if kind is None:
            raise ConfigError(undetected(args.config))
        summary, warnings = resolve(CONFIG_KINDS[kind].check)(args.config, args.set, args.plugin)
        print(f"{args.config}: valid {kind} config: {summary}")
        for warning in warnings:
            warn(warning)
        return 0
