"""A run's MCAP opened in Lichtblick, the open-source Foxglove Studio, in a real browser.

A static build of Lichtblick (``../shared/lichtblick/web``, or ``MRRSIM_LICHTBLICK``) and a
freshly recorded run are served from one local origin by a server that answers HTTP Range
requests (``range_server.py``), and the run is opened with its ``foxglove_layout.json`` through
the URL parameters ``ds=remote-file``, ``ds.url`` and ``layoutUrl``. Checked, as a person would:

- the console holds no error and no schema or parse message, and the Topics list every channel
  the file's own summary names (read by the ``mcap`` reader);
- the arm is there at a seek: at t ≈ 0 and mid-run, the housings' blue and the payload's red (the
  model's rgba) each cover ≥ 80 % of the pixels they cover when playback reaches that time, and
  the payload's centroid is within 5 px of where it is then; the robot spans 20–80 % of the 3D
  panel's width;
- the plots draw lines.

"When playback reaches that time" is a page opened a little before it and played at a slow
speed, then paused; the time it paused at is read from the playback bar (to the ms), and the
seek opens a fresh page at exactly that time. Two negative controls, with the same layout: the
file rewritten with one ``foxglove.FrameTransform`` message per link on ``/tf`` (how mrrsim wrote
it before, where a seek fills in only the last link's) fails at t ≈ 0, and the file with its
transforms cut after t = 0 fails mid-run. Screenshots stay in ``logs/browser/``.
"""

from __future__ import annotations

import os
import re
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from urllib.request import Request, urlopen

import numpy as np
import pytest
from browser_tools import CHROMIUM_ARGS, SHOTS, VIEWPORT, chromium, colour_mask, hsv, missing, png, robot_colours
from browser_tools import short_run
from foxglove.messages import FrameTransform, Quaternion, Timestamp, Vector3
from mcap.reader import make_reader
from mcap.writer import Writer
from mcap_protobuf.decoder import DecoderFactory
from range_server import RangeServer

ROOT = Path(__file__).resolve().parents[2]
RUN_SECONDS, MID = 4.0, 2.0
#: Playback speed and wall time of a reference: 1 % of real time for 2 s reaches 20 ms on.
SLOW, PLAY_S = 0.01, 2.0
#: How far past its start a reference's playback may have run, s of run time: 0.02 s as planned, a
#: loaded machine's browser once 0.105 s (the seek goes to the time read off the bar, whatever it is).
NEAR = 0.25
#: The 3D panel's own buttons (top right, px from the panel's corner), left out of its measures.
TOOLBAR = 64
TF = "/tf"


def lichtblick_web() -> Path:
    """The Lichtblick build: ``MRRSIM_LICHTBLICK``, else ``../shared/lichtblick`` beside this
    checkout, else beside the checkout it was cloned from (CI runs a clean clone of main)."""
    if os.environ.get("MRRSIM_LICHTBLICK"):
        candidates = [Path(os.environ["MRRSIM_LICHTBLICK"])]
    else:
        candidates = [ROOT.parent / "shared" / "lichtblick"]
        origin = subprocess.run(["git", "-C", str(ROOT), "remote", "get-url", "origin"], capture_output=True, text=True)
        if origin.returncode == 0 and Path(origin.stdout.strip()).is_dir():
            candidates.append(Path(origin.stdout.strip()).resolve().parent / "shared" / "lichtblick")
    for candidate in candidates:
        for web in (candidate / "web", candidate):  # the build's folder, or the one holding it
            if (web / "index.html").is_file():
                return web
    missing("Lichtblick test", [f"no Lichtblick build at {' or '.join(str(c / 'web') for c in candidates)}"])


# -- the negative controls: the same file with its transforms rewritten ---------------------------


def _rewrite(source: Path, target: Path, tf_messages) -> None:
    """Copy ``source`` to ``target`` message by message, each ``/tf`` message replaced by what
    ``tf_messages(schema, message)`` returns: a schema (name, encoding, data) and the encoded
    messages to write at its log time."""
    with source.open("rb") as stream, target.open("wb") as out:
        writer = Writer(out)
        writer.start()
        schemas, channels = {}, {}
        for schema, channel, message in make_reader(stream).iter_messages(log_time_order=False):
            if channel.topic == TF:
                key, encoded = tf_messages(schema, message)
            else:
                key, encoded = _key(schema), [message.data]
            if channel.topic not in channels:
                if key not in schemas:
                    schemas[key] = writer.register_schema(*key)
                channels[channel.topic] = writer.register_channel(channel.topic, channel.message_encoding, schemas[key])
            for data in encoded:
                writer.add_message(channels[channel.topic], message.log_time, data, message.log_time)
        writer.finish()


def _key(schema) -> tuple[str, str, bytes]:
    return schema.name, schema.encoding, bytes(schema.data)


def one_message_per_link(source: Path, target: Path) -> None:
    """``/tf`` as mrrsim wrote it before: one ``foxglove.FrameTransform`` per link, all at the
    tick's log time (decoded by ``mcap-protobuf-support``, encoded by the foxglove SDK)."""
    decode = DecoderFactory().decoder_for

    def per_link(schema, message):
        transforms = decode("protobuf", schema)(message.data).transforms
        return _key(FrameTransform.get_schema()), [
            FrameTransform(
                timestamp=Timestamp(sec=t.timestamp.seconds, nsec=t.timestamp.nanos),
                parent_frame_id=t.parent_frame_id,
                child_frame_id=t.child_frame_id,
                translation=Vector3(x=t.translation.x, y=t.translation.y, z=t.translation.z),
                rotation=Quaternion(x=t.rotation.x, y=t.rotation.y, z=t.rotation.z, w=t.rotation.w),
            ).encode()
            for t in transforms
        ]

    _rewrite(source, target, per_link)


def transforms_at_start_only(source: Path, target: Path) -> None:
    """The file with every ``/tf`` message after t = 0 dropped."""
    _rewrite(source, target, lambda schema, message: (_key(schema), [message.data] if message.log_time == 0 else []))


# -- the measures on a screenshot -----------------------------------------------------------------


@dataclass
class View:
    """One screenshot of the app and where its panels are, px (x0, x1, y0, y1)."""

    image: np.ndarray
    panel_3d: tuple[int, int, int, int]
    plots: list[tuple[int, int, int, int]]
    time: float | None = None
    console: list[str] = field(default_factory=list)
    topics: str = ""


def _inside(view: View) -> np.ndarray:
    """The 3D panel's drawing below its title bar, its own buttons masked out (white)."""
    x0, x1, y0, y1 = view.panel_3d
    image = view.image[y0 + 40 : y1 - 2, x0 + 2 : x1 - 2, :3].copy()
    image[: 4 * TOOLBAR, -TOOLBAR:] = image[-1, 0]
    return image


def arm(view: View) -> dict[str, tuple[int, np.ndarray | None]]:
    """Per robot colour (housing, mass): its pixel count in the 3D panel and their centroid (x, y)."""
    image = _inside(view)
    out = {}
    for name, hue in robot_colours("perpendicular").items():
        ys, xs = np.nonzero(colour_mask(image, hue))
        out[name] = (len(xs), np.array([xs.mean(), ys.mean()]) if len(xs) else None)
    return out


def arm_differences(seek: View, playback: View) -> list[str]:
    """Why the arm at a seek is not the arm that playback shows at that time (empty: it is)."""
    got, want = arm(seek), arm(playback)
    problems = []
    for name, (count, centre) in want.items():
        assert count >= 200, f"the reference shows too little {name} ({count} px) to compare"
        if got[name][0] < 0.8 * count:
            problems.append(f"{name}: {got[name][0]} px against {count} in playback")
    centre, seen = want["mass"][1], got["mass"][1]
    if seen is not None and np.linalg.norm(seen - centre) > 5:
        problems.append(f"payload centroid {np.round(seen)} against {np.round(centre)} in playback")
    return problems


def robot_span(view: View) -> float:
    """The width of what differs from the 3D panel's background, over the panel's width."""
    image = _inside(view).astype(int)
    background = np.median(image.reshape(-1, 3), axis=0)
    columns = np.nonzero((np.abs(image - background).sum(axis=-1) > 30).any(axis=0))[0]
    return (columns.max() - columns.min() + 1) / (view.panel_3d[1] - view.panel_3d[0]) if len(columns) else 0.0


def line_pixels(view: View) -> list[int]:
    """Per plot's chart: pixels in a saturated colour (series lines; grid and labels are grey)."""
    counts = []
    for x0, x1, y0, y1 in view.plots:
        pixels = hsv(view.image[y0:y1, x0:x1])
        counts.append(int(np.sum((pixels[..., 1] >= 0.2) & (pixels[..., 2] >= 0.3))))
    return counts


# -- the app in the browser ------------------------------------------------------------------------


def _seconds(shown: str) -> float:
    """The playback bar's time of day in UTC, "1970-01-01 12:00:02.013 AM UTC", as seconds from
    the epoch (recordings start there: log time is simulated time)."""
    found = re.search(r"(\d{4}-\d\d-\d\d) (\d\d?):(\d\d):(\d\d\.\d+) (AM|PM)", shown)
    assert found, f"no time in the playback bar: {shown!r}"
    day, hours, minutes, seconds, half = found.groups()
    assert day == "1970-01-01", shown
    return (int(hours) % 12 + 12 * (half == "PM")) * 3600 + int(minutes) * 60 + float(seconds)


def _box(element) -> tuple[int, int, int, int]:
    b = element.bounding_box()
    return int(b["x"]), int(b["x"] + b["width"]), int(b["y"]), int(b["y"] + b["height"])


class Lichtblick:
    """Pages of the app in one browser context (which caches the build's files), on the files of a
    run directory served at ``/run/`` beside the build, with the run's ``layout``."""

    def __init__(self, context, origin: str, layout: str) -> None:
        self.context, self.origin, self.layout = context, origin, layout

    def _page(self, name: str, at: float, layout: str):
        """A new page on ``name`` with ``layout``, sought to ``at`` (s), once its panels are up."""
        sec, nsec = divmod(round(at * 1e9), 10**9)
        stamp = f"{time.strftime('%Y-%m-%dT%H:%M:%S', time.gmtime(sec))}.{nsec:09d}Z"
        url = f"{self.origin}/?ds=remote-file&ds.url={self.origin}/run/{name}&layoutUrl={self.origin}/run/{layout}"
        page = self.context.new_page()
        console: list[str] = []
        page.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
        page.on("pageerror", lambda err: console.append(f"error: {err}"))
        page.goto(f"{url}&time={stamp}")
        page.wait_for_selector("[data-testid='panel-mouseenter-container 3D!robot'] canvas", timeout=120_000)
        page.wait_for_selector("text=/joint_state.q[0]", timeout=120_000)
        return page, console

    def _settled(self, page, console: list[str], shot: str, at: float | None = None) -> View:
        """Screenshots until the 3D panel is the same in two in a row (the app has drawn what it
        will), at most 60 s."""
        panel = _box(page.query_selector("[data-testid='panel-mouseenter-container 3D!robot']"))
        plots = []
        for container in page.query_selector_all("[data-testid^='panel-mouseenter-container Plot!']"):
            canvases = [_box(c) for c in container.query_selector_all("canvas")]
            plots.append(max(canvases, key=lambda b: (b[1] - b[0]) * (b[3] - b[2])))
        path, before, deadline = SHOTS / shot, None, time.monotonic() + 60
        while time.monotonic() < deadline:
            time.sleep(0.5)
            page.screenshot(path=path)
            view = View(png(path), panel, plots, at, list(console))
            if before is not None and np.array_equal(_inside(view), _inside(before)):
                break
            before = view
        return view

    def seek(self, name: str, at: float, shot: str) -> View:
        """The app opened on ``name`` at time ``at`` (s): its seek, with no playback; and the
        text of its Topics list."""
        page, console = self._page(name, at, self.layout)
        view = self._settled(page, console, shot, at)
        page.click("[data-testid='topics-left']")
        page.wait_for_selector(f"text={TF}", timeout=30_000)
        view.topics = page.inner_text("[data-testid='sidebar-left']")
        page.close()
        return view

    def playback(self, name: str, start: float, shot: str, slow_layout: str) -> View:
        """The app opened at ``start``, played at ``SLOW`` speed for ``PLAY_S`` s, paused: the arm
        as playback leaves it, and the time it shows."""
        page, console = self._page(name, start, slow_layout)

        def shown() -> float:
            return _seconds(page.input_value("[data-testid='PlaybackTime-text'] input"))

        page.click("[data-testid='play-button']")
        _until(lambda: shown() > start, "playback did not start")
        time.sleep(PLAY_S)
        page.click("[data-testid='play-button']")
        paused = []
        _until(lambda: paused.append(shown()) or paused[-2:] == [paused[-1]] * 2, "playback did not pause")
        view = self._settled(page, console, shot)
        view.time = shown()
        assert view.time == paused[-1], "the time moved after the pause"
        page.close()
        return view


def _until(done, what: str, timeout: float = 30.0) -> None:
    """Poll ``done()`` every 0.5 s until it is true; fail with ``what`` after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < deadline, what
        time.sleep(0.5)


@pytest.mark.slow
def test_lichtblick_draws_the_arm_at_every_seek_lists_the_topics_and_plots_the_run(tmp_path):
    from playwright.sync_api import sync_playwright

    executable, web = chromium(), lichtblick_web()
    run = short_run(tmp_path, "perpendicular", RUN_SECONDS)
    recording = "perpendicular__it2_varying.mcap"
    one_message_per_link(run / recording, run / "one_per_link.mcap")
    transforms_at_start_only(run / recording, run / "start_only.mcap")
    layout = (run / "foxglove_layout.json").read_text()
    (run / "slow_layout.json").write_text(re.sub(r'"speed": [0-9.]+', f'"speed": {SLOW}', layout))
    with (run / recording).open("rb") as stream:
        summary = make_reader(stream).get_summary()
    recorded = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    SHOTS.mkdir(parents=True, exist_ok=True)

    with RangeServer({"/run/": run, "/": web}) as server, sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        context = browser.new_context(viewport=VIEWPORT, timezone_id="UTC")
        app = Lichtblick(context, server.origin, "foxglove_layout.json")
        start = app.playback(recording, 0.0, "lichtblick_playback_start.png", "slow_layout.json")
        middle = app.playback(recording, MID, "lichtblick_playback_mid.png", "slow_layout.json")
        seeks = [app.seek(recording, ref.time, f"lichtblick_seek_{i}.png") for i, ref in enumerate((start, middle))]
        per_link = app.seek("one_per_link.mcap", start.time, "lichtblick_one_per_link_start.png")
        start_only = app.seek("start_only.mcap", middle.time, "lichtblick_start_only_mid.png")
        browser.close()

    assert 0 < start.time <= NEAR and MID < middle.time <= MID + NEAR, (start.time, middle.time)
    for view in (start, middle, *seeks):
        bad = [m for m in view.console if m.startswith("error") or re.search(r"schema|pars(e|ing)", m, re.I)]
        assert not bad, bad
        assert not [m for m in view.console if "Missing transform" in m]
    for topic, schema in recorded.items():
        listed = seeks[0].topics
        assert topic in listed and schema in listed, f"{topic} ({schema}) not in the Topics list: {listed}"
    for seek, reference in zip(seeks, (start, middle)):
        assert arm_differences(seek, reference) == [], f"at t = {reference.time} s"
        assert 0.2 <= robot_span(seek) <= 0.8, robot_span(seek)
        assert min(line_pixels(seek)) >= 100, line_pixels(seek)
    # The negative controls fail the same checks.
    assert arm_differences(per_link, start), "one FrameTransform per link: the arm should be missing at a seek"
    assert arm_differences(start_only, middle), "transforms only at t = 0: the arm should be at its start pose"


def test_the_range_server_answers_ranges_with_the_files_bytes(tmp_path):
    """Each range form against the file's own slice; a range past the end is refused (416)."""
    data = bytes(range(256)) * 40
    (tmp_path / "f.bin").write_bytes(data)
    with RangeServer({"/": tmp_path}) as server:
        url = f"{server.origin}/f.bin"
        for header, want in [("bytes=0-9", data[:10]), ("bytes=100-", data[100:]), ("bytes=-7", data[-7:])]:
            with urlopen(Request(url, headers={"Range": header})) as answer:
                assert answer.status == 206 and answer.headers["Accept-Ranges"] == "bytes"
                assert answer.read() == want
        with urlopen(url) as answer:
            assert answer.status == 200 and answer.read() == data
        with pytest.raises(Exception, match="416"):
            urlopen(Request(url, headers={"Range": f"bytes={len(data)}-"}))


def test_the_arm_measures_fail_without_the_arm():
    """A seek view without the payload, or with it moved 8 px, differs from the reference; the same
    view does not; the span of a 100 px block in a 500 px panel is 0.2."""
    image = np.full((900, 1600, 4), 244, dtype=np.uint8)
    image[..., 3] = 255
    reference = image.copy()
    reference[300:340, 500:540, :3] = (38, 89, 153)  # the housing's blue, 0.15 0.35 0.6
    reference[360:380, 420:440, :3] = (191, 77, 51)  # the payload's red, 0.75 0.3 0.2
    box = (300, 800, 44, 820)
    ref = View(reference, box, [])
    assert arm_differences(View(reference.copy(), box, []), ref) == []
    no_payload = reference.copy()
    no_payload[360:380, 420:440, :3] = 244
    assert arm_differences(View(no_payload, box, []), ref) == ["mass: 0 px against 400 in playback"]
    moved = reference.copy()
    moved[360:380, 420:440, :3] = 244
    moved[360:380, 428:448, :3] = (191, 77, 51)
    assert len(arm_differences(View(moved, box, []), ref)) == 1
    block = image.copy()
    block[400:500, 402:502, :3] = 0
    assert robot_span(View(block, box, [])) == pytest.approx(0.2)
