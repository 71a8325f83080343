"""What the browser tests share: Debian's chromium for Playwright (``playwright install`` cannot
download browsers here), a short recorded run, and the screenshot measures of the robot's own
colours.

Outside CI a missing browser skips a test with the reason; in CI (``CI`` set, as ``.ci/run`` sets
it) it fails.
"""

from __future__ import annotations

import colorsys
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import yaml

from mrrsim.config import standard_robot
from mrrsim.resources import configs_dir
from mrrsim.robot import build, link_frames
from required_tools import missing

#: SwiftShader's software WebGL, for the 3D views on a machine without a GPU.
CHROMIUM_ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
VIEWPORT = {"width": 1600, "height": 900}
#: Where the tests leave their screenshots.
SHOTS = Path(__file__).resolve().parents[2] / "logs" / "browser"


def chromium() -> str:
    """The system chromium's path, once Playwright is known to import."""
    path = os.environ.get("MRRSIM_CHROMIUM") or shutil.which("chromium")
    reasons = []
    if path is None or not os.access(path, os.X_OK):
        reasons.append(f"no chromium at {path or 'PATH'} (apt-get install chromium, or set MRRSIM_CHROMIUM)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        reasons.append("playwright is not installed (pip install '.[test]')")
    missing("browser test", reasons)
    return path


def short_run(tmp_path: Path, robot: str, duration: float) -> Path:
    """The paper's IT2 varying controller on one standard robot for ``duration`` s, recorded by
    the installed ``mrrsim run``; its run directory."""
    config = yaml.safe_load((configs_dir() / "paper_handtuned.yaml").read_text())
    config["robots"] = [robot]
    config["controllers"] = [c for c in config["controllers"] if c["name"] == "IT2 varying"]
    config["baseline"] = "IT2 varying"
    config["sim"]["duration"] = duration
    path = tmp_path / "browser.yaml"
    path.write_text(yaml.safe_dump(config))
    mrrsim = Path(sys.executable).with_name("mrrsim")
    logs = tmp_path / "logs"
    done = subprocess.run(
        [mrrsim, "run", str(path), "--logs", str(logs), "--quiet", "--no-figures"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    (run,) = logs.iterdir()
    return run


def png(path: Path) -> np.ndarray:
    """A screenshot as uint8 RGBA, rows × columns × 4."""
    import matplotlib.image

    return np.asarray(matplotlib.image.imread(path) * 255, dtype=np.uint8)


def hsv(image: np.ndarray) -> np.ndarray:
    from matplotlib.colors import rgb_to_hsv

    return rgb_to_hsv(image[..., :3] / 255.0)


def region(image: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """``image[y0:y1, x0:x1]`` for a box (x0, x1, y0, y1), px."""
    x0, x1, y0, y1 = box
    return image[y0:y1, x0:x1]


def robot_colours(robot: str = "parallel") -> dict[str, float]:
    """Hue (0–1) per saturated geom colour of a standard robot's boxes and cylinders, by the
    geom's own name (``housing``, ``mass``), from the model's rgba."""
    model = build(standard_robot(robot))[0]
    hues = {}
    for geom in link_frames(model).geoms:
        h, s, _ = colorsys.rgb_to_hsv(*geom.rgba[:3])
        if s >= 0.4 and geom.type in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER):
            hues[geom.name.rsplit("/", 1)[-1]] = h
    return hues


def colour_mask(image: np.ndarray, hue: float) -> np.ndarray:
    """Pixels of ``hue`` (±10°) with saturation ≥ 0.35 and value ≥ 0.15: shading changes a
    surface's brightness and saturation, not its hue."""
    pixels = hsv(image)
    distance = np.abs((pixels[..., 0] - hue + 0.5) % 1.0 - 0.5) * 360
    return (distance < 10) & (pixels[..., 1] >= 0.35) & (pixels[..., 2] >= 0.15)
