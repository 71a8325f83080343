"""A real browser on ``mrrsim view --web``: Playwright drives Debian's chromium (``playwright
install`` cannot download browsers here) with SwiftShader's software WebGL, opens the served Rerun
viewer on a short run, and checks the screenshot for what a person would see: the robot's own
colours in the 3D view and plotted lines in the plots. Outside CI a missing browser skips the test;
in CI (``CI`` set, as ``.ci/run`` sets it) it fails. The screenshot stays in ``logs/browser/``."""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from browser_tools import CHROMIUM_ARGS, SHOTS, VIEWPORT, chromium, colour_mask, hsv, png, region, robot_colours
from browser_tools import short_run

SHOT = SHOTS / "mrrsim_view_web.png"
#: Where Rerun 0.41 puts the default blueprint's views in a 1600×900 page, px (x0, x1, y0, y1): its
#: sources/blueprint panel takes x < 200, the selection panel x > 1300, the time panel y > 750; the
#: blueprint gives the 3D view 2/5 of the rest.
VIEW_3D = (205, 630, 40, 745)
PLOTS = (650, 1295, 40, 745)


def robot_colour_pixels(image: np.ndarray) -> dict[str, int]:
    """Per saturated geom colour of the parallel robot: its pixels in the 3D view."""
    view = region(image, VIEW_3D)
    return {name: int(np.sum(colour_mask(view, hue))) for name, hue in robot_colours().items()}


def line_pixels(image: np.ndarray) -> int:
    """Pixels of the plots' region in a saturated colour: Rerun draws series lines in saturated
    colours, and the empty plots' grid, axes and labels in greys."""
    pixels = hsv(region(image, PLOTS))
    return int(np.sum((pixels[..., 1] >= 0.5) & (pixels[..., 2] >= 0.3)))


@pytest.mark.slow
def test_the_web_viewer_shows_the_robot_and_plotted_data_in_a_real_browser(tmp_path):
    from playwright.sync_api import sync_playwright

    executable = chromium()
    run = short_run(tmp_path, "parallel", 3.0)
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
            browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport=VIEWPORT)
            page.goto(url)
            deadline, robot, lines = time.monotonic() + 120, {}, 0
            while time.monotonic() < deadline:  # the viewer fetches the recording over its gRPC proxy
                time.sleep(3)
                page.screenshot(path=SHOT)
                image = png(SHOT)
                robot, lines = robot_colour_pixels(image), line_pixels(image)
                if robot and min(robot.values()) >= 40 and lines >= 2000:
                    break
            browser.close()
    finally:
        server.terminate()  # mrrsim view stops its viewer on SIGTERM (tested in test_record.py)
        server.wait(timeout=30)
    assert robot and min(robot.values()) >= 40, f"robot colours in the 3D view: {robot}; see {SHOT}"
    assert lines >= 2000, f"{lines} plotted-line pixels in the plots; see {SHOT}"


def test_the_screenshot_checks_fail_on_a_page_without_the_recording():
    """The two measures on a blank (white) page and on one with grey plot furniture only: zero."""
    blank = np.full((VIEWPORT["height"], VIEWPORT["width"], 4), 255, dtype=np.uint8)
    blank[VIEW_3D[2] : VIEW_3D[3] : 40, :, :3] = 180  # grid lines, greys
    assert max(robot_colour_pixels(blank).values()) == 0 and line_pixels(blank) == 0
    blank[100:140, 300:340, :3] = (38, 89, 153)  # the housing's blue, 0.15 0.35 0.6
    assert robot_colour_pixels(blank)["housing"] == 1600
