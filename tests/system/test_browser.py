"""A real browser on ``mrrsim view --web``: Playwright drives Debian's chromium (``playwright
install`` cannot download browsers here) with SwiftShader's software WebGL, opens the served Rerun
viewer on a short run, and checks the screenshot for what a person would see: the robot's own
colours in the 3D view and plotted lines in the plots. Outside CI a missing browser skips the test;
in CI (``CI`` set, as ``.ci/run`` sets it) it fails. The screenshot stays in ``logs/browser/``."""

from __future__ import annotations

import colorsys
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from mrrsim.config import standard_robot
from mrrsim.resources import configs_dir
from mrrsim.robot import build, link_frames

SHOT = Path(__file__).resolve().parents[2] / "logs" / "browser" / "mrrsim_view_web.png"
VIEWPORT = {"width": 1600, "height": 900}
#: Where Rerun 0.41 puts the default blueprint's views in a 1600×900 page, px (x0, x1, y0, y1): its
#: sources/blueprint panel takes x < 200, the selection panel x > 1300, the time panel y > 750; the
#: blueprint gives the 3D view 2/5 of the rest.
VIEW_3D = (205, 630, 40, 745)
PLOTS = (650, 1295, 40, 745)


def _chromium() -> str:
    """The system chromium, or a skip (outside CI) / failure (in CI) that says what is missing."""
    path = os.environ.get("MRRSIM_CHROMIUM") or shutil.which("chromium")
    missing = []
    if path is None or not os.access(path, os.X_OK):
        missing.append(f"no chromium at {path or 'PATH'} (apt-get install chromium, or set MRRSIM_CHROMIUM)")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        missing.append("playwright is not installed (pip install '.[test]')")
    if missing:
        (pytest.fail if os.environ.get("CI") else pytest.skip)("browser test: " + "; ".join(missing))
    return path


def _hsv(image: np.ndarray) -> np.ndarray:
    from matplotlib.colors import rgb_to_hsv

    return rgb_to_hsv(image[..., :3] / 255.0)


def _region(image: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    x0, x1, y0, y1 = box
    return image[y0:y1, x0:x1]


def robot_colour_pixels(image: np.ndarray) -> dict[str, int]:
    """Per saturated geom colour of the parallel robot: pixels of the 3D view of its hue (±10°),
    saturation ≥ 0.35 and value ≥ 0.15 (shading changes brightness and saturation, not hue)."""
    model = build(standard_robot("parallel"))[0]
    hsv = _hsv(_region(image, VIEW_3D))
    counts = {}
    for geom in link_frames(model).geoms:
        h, s, _ = colorsys.rgb_to_hsv(*geom.rgba[:3])
        if s < 0.4 or geom.type not in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER):
            continue
        distance = np.abs((hsv[..., 0] - h + 0.5) % 1.0 - 0.5) * 360
        counts[geom.name.rsplit("/", 1)[-1]] = int(
            np.sum((distance < 10) & (hsv[..., 1] >= 0.35) & (hsv[..., 2] >= 0.15))
        )
    return counts


def line_pixels(image: np.ndarray) -> int:
    """Pixels of the plots' region in a saturated colour: Rerun draws series lines in saturated
    colours, and the empty plots' grid, axes and labels in greys."""
    hsv = _hsv(_region(image, PLOTS))
    return int(np.sum((hsv[..., 1] >= 0.5) & (hsv[..., 2] >= 0.3)))


def _short_run(tmp_path: Path) -> Path:
    """The paper's IT2 varying controller on the parallel robot for 3 s, recorded."""
    config = yaml.safe_load((configs_dir() / "paper.yaml").read_text())
    config["robots"] = ["parallel"]
    config["controllers"] = [c for c in config["controllers"] if c["name"] == "IT2 varying"]
    config["baseline"] = "IT2 varying"
    config["sim"]["duration"] = 3.0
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


@pytest.mark.slow
def test_the_web_viewer_shows_the_robot_and_plotted_data_in_a_real_browser(tmp_path):
    from playwright.sync_api import sync_playwright

    chromium = _chromium()
    run = _short_run(tmp_path)
    mrrsim = Path(sys.executable).with_name("mrrsim")
    server = subprocess.Popen(
        [mrrsim, "view", "--web", str(run)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        url = None
        for line in server.stdout:
            if match := re.search(r"(http://127\.0\.0\.1:\d+/\S+)", line):
                url = match.group(1)
                break
        assert url, "mrrsim view --web printed no URL"
        SHOT.parent.mkdir(parents=True, exist_ok=True)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(
                executable_path=chromium, args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
            )
            page = browser.new_page(viewport=VIEWPORT)
            page.goto(url)
            deadline, robot, lines = time.monotonic() + 120, {}, 0
            while time.monotonic() < deadline:  # the viewer fetches the recording over its gRPC proxy
                time.sleep(3)
                page.screenshot(path=SHOT)
                image = _png(SHOT)
                robot, lines = robot_colour_pixels(image), line_pixels(image)
                if robot and min(robot.values()) >= 40 and lines >= 2000:
                    break
            browser.close()
    finally:
        server.terminate()  # mrrsim view stops its viewer on SIGTERM (tested in test_record.py)
        server.wait(timeout=30)
    assert robot and min(robot.values()) >= 40, f"robot colours in the 3D view: {robot}; see {SHOT}"
    assert lines >= 2000, f"{lines} plotted-line pixels in the plots; see {SHOT}"


def _png(path: Path) -> np.ndarray:
    import matplotlib.image

    return np.asarray(matplotlib.image.imread(path) * 255, dtype=np.uint8)


def test_the_screenshot_checks_fail_on_a_page_without_the_recording():
    """The two measures on a blank (white) page and on one with grey plot furniture only: zero."""
    blank = np.full((VIEWPORT["height"], VIEWPORT["width"], 4), 255, dtype=np.uint8)
    blank[VIEW_3D[2] : VIEW_3D[3] : 40, :, :3] = 180  # grid lines, greys
    assert max(robot_colour_pixels(blank).values()) == 0 and line_pixels(blank) == 0
    blank[100:140, 300:340, :3] = (38, 89, 153)  # the housing's blue, 0.15 0.35 0.6
    assert robot_colour_pixels(blank)["housing"] == 1600
