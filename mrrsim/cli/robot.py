"""The robot's commands: ``identify`` (plant parameters from logs) and ``model`` (a robot's MJCF)."""

from __future__ import annotations

from pathlib import Path

from mrrsim.cli.base import Command, error, plugins_option


class Identify(Command):
    """Fit a robot's plant parameters to recordings; print the estimates and where the outputs went."""

    name = "identify"
    help = "fit a robot's friction, damping, inertia and payload to recorded joint data (mujoco.sysid)"

    def add_arguments(self, parser):
        parser.add_argument("config", help="identification YAML: robot, parameters with bounds, recordings")
        parser.add_argument(
            "--logs", default="logs", help="directory that receives the output directory (default logs)"
        )
        plugins_option(parser)

    def run(self, args):
        import mujoco.sysid

        if not hasattr(mujoco.sysid, "optimize"):  # its __init__ exports nothing without the extra's packages
            error(self.name, "needs MuJoCo's system-identification extra: pip install 'mujoco[sysid]'")
            return 2
        from mrrsim.config.kinds import CONFIG_KINDS, load_config, resolve
        from mrrsim.experiment.build import robot_description
        from mrrsim.identify.run import table

        config = load_config(self.name, args.config, (), args.plugin)
        outcome = resolve(CONFIG_KINDS[self.name].driver)(config, Path(args.config).resolve().parent, Path(args.logs))
        print(table(outcome.result))
        print(f"wrote {outcome.directory}: " + ", ".join(p.name for p in outcome.files))
        original = robot_description(config.robot).name
        print(
            f"the identified robot: {outcome.robot}, named {original}_identified so that it runs beside {original} "
            f"in one table: mrrsim run EXPERIMENT --set 'robots=[{original}, {outcome.robot}]' ({original} as your "
            "experiment names it)"
        )
        return 0


class Model(Command):
    """Assemble the robot of a config, write its MJCF and scene, print its parameter table."""

    name = "model"
    help = "assemble a robot config into MJCF and print its parameters"

    def add_arguments(self, parser):
        parser.add_argument("config", help="robot YAML (modules, or file: with its drives), or an MJCF/URDF file")
        parser.add_argument("--out", default="logs/models", help="directory for <name>.xml and <name>_scene.xml")
        plugins_option(parser)

    def run(self, args):
        from mrrsim.config import load_robot
        from mrrsim.config.plugins import load_flags
        from mrrsim.robot import RobotDescription, parameter_table, write_model

        load_flags(args.plugin)
        description = load_robot(args.config)
        model_path, scene_path = write_model(description, Path(args.out))
        rows = parameter_table(description)
        if isinstance(description, RobotDescription):
            what = f"{len(description.modules)} modules"
        else:
            what = f"{len(description.joints)} controlled joints of {description.file}"
        print(f"robot {description.name}: {what}")
        width = max(10, *(len(r[0]) for r in rows))
        print(f"{'module':<{width}} {'kind':<8} {'parameter':<20} {'value':>12}  unit")
        for instance, kind, name, value, unit in rows:
            print(f"{instance:<{width}} {kind:<8} {name:<20} {value:>12.6g}  {unit}")
        print(f"wrote {model_path}\nwrote {scene_path}")
        return 0
