"""Regenerate the standard robot models in models/ from configs/robots/*.yaml.

    python scripts/build_models.py

Writes models/mrr_<configuration>.xml and models/mrr_<configuration>_scene.xml for each
standard configuration. tests/robot/test_robot_models.py fails if the committed files differ from
what this produces.
"""

from __future__ import annotations

from mrrsim.config.robot import STANDARD_ROBOTS, standard_robot
from mrrsim.resources import models_dir
from mrrsim.robot import write_model


def main() -> None:
    for name in STANDARD_ROBOTS:
        for path in write_model(standard_robot(name), models_dir()):
            print(f"wrote {path}")


if __name__ == "__main__":
    main()
