"""The docs site: built by Sphinx with warnings as errors and the gallery executed, opened in a
real browser, and every command its pages show either run here, run by CI, or marked as not run
with a reason.

The site is built once per test session, in a copy of ``docs/`` and ``examples/`` (so that
the build leaves nothing in the checkout), by the command the pages show, and shared by the
pytest-xdist workers through a lock file.
"""

from __future__ import annotations

import fcntl
import itertools
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from browser_tools import SHOTS, VIEWPORT, chromium
from cli_runner import in_process
from range_server import RangeServer

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
GALLERY = ROOT / "examples" / "gallery"
BIN = Path(sys.executable).parent
#: The command the pages show after the install (getting-started.md, README.md); run as it is.
BUILD = "sphinx-build -W docs docs/_build/html"
#: Markers a shown command may carry, and what each allows.
NOT_RUN = re.compile(r"<!-- not run: (.+?) -->")
RUN_BY = re.compile(r"<!-- run by: (.+?) -->")
FRAGMENT = re.compile(r"<!-- fragment: (.+?) -->")
#: The commands run elsewhere than this file, by who runs them.
RUN_ELSEWHERE = {
    "the README's main command (.ci/run)": "main-command",
    "the README's test command (.ci/run)": "test-command",
    "the docs build test (tests/system/test_docs_site.py)": "docs-build",
}
MAX_NOT_RUN = 10


def pages() -> list[Path]:
    """Every Markdown page of the site, and the README."""
    return sorted(DOCS.rglob("*.md")) + [ROOT / "README.md"]


def blocks(path: Path) -> list[tuple[str, str, str | None, int]]:
    """(language, text, the marker comment just above it or None, line) of each fenced block."""
    found, lines = [], path.read_text().splitlines()
    i = 0
    while i < len(lines):
        fence = re.match(r"^(\s*)```(\S*)\s*$", lines[i])
        if not fence:
            i += 1
            continue
        indent, language, start = fence.group(1), fence.group(2), i
        j = i + 1
        while not lines[j].startswith(f"{indent}```"):
            j += 1
        above = next((lines[k].strip() for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        marker = above if above.startswith("<!--") else None
        text = "\n".join(line[len(indent) :] for line in lines[start + 1 : j])
        found.append((language, text, marker, start + 1))
        i = j + 1
    return found


def commands(text: str) -> list[str]:
    """The ``$ `` lines of a console block."""
    return [line[2:] for line in text.splitlines() if line.startswith("$ ")]


def readme_command(marker: str) -> str:
    """The README's command after ``<!-- marker -->``, as .ci/run extracts it."""
    lines = (ROOT / "README.md").read_text().splitlines()
    start = lines.index(f"<!-- {marker} -->")
    return lines[start + 2]


def shown() -> list[tuple[str, str, str, str | None]]:
    """(page:line, language, text, marker) of every console and python block of the pages."""
    return [
        (f"{path.relative_to(ROOT)}:{line}", language, text, marker)
        for path in pages()
        for language, text, marker, line in blocks(path)
        if language in ("console", "python")
    ]


def environment() -> dict[str, str]:
    """The tests' environment with this interpreter's scripts (mrrsim, sphinx-build) first on PATH."""
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "MPLBACKEND": "Agg"}


#: The unmarked blocks, which :func:`test_a_shown_command_runs` runs: (page:line, language, text).
TO_RUN = [(where, language, text) for where, language, text, marker in shown() if marker is None]


@pytest.fixture(scope="session")
def site(tmp_path_factory, worker_id) -> Path:
    """The built site's html directory: built once for all workers, or the build's failure."""
    shared = tmp_path_factory.getbasetemp()
    if worker_id != "master":
        shared = shared.parent
    source, html, failed = shared / "docs-site", shared / "docs-site" / "docs" / "_build" / "html", shared / "docs-failed"
    with open(shared / "docs-site.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (html / "index.html").is_file() and not failed.is_file():
            ignore = shutil.ignore_patterns("_build", "auto_examples", "sg_execution_times.rst", "__pycache__", "logs")
            shutil.copytree(DOCS, source / "docs", ignore=ignore)
            shutil.copytree(ROOT / "examples", source / "examples", ignore=ignore)
            done = subprocess.run(shlex.split(BUILD), cwd=source, env=environment(), capture_output=True, text=True)
            (source / "build.log").write_text(done.stdout + done.stderr)
            if done.returncode != 0:
                failed.write_text(done.stderr[-8000:])
    if failed.is_file():
        pytest.fail(f"{BUILD} failed:\n{failed.read_text()}")
    return html


def test_the_site_builds_with_warnings_as_errors_and_every_page_is_in_it(site):
    """-W turns every warning (a broken link, a page in no toctree, a docstring reST cannot read)
    into a failed build; each Markdown page, each API page and the gallery are in the output."""
    for path in pages()[:-1]:
        page = path.relative_to(DOCS).with_suffix(".html")
        assert (site / page).is_file(), page
    for layer in ("fuzzy", "control", "robot", "sim", "experiment", "record", "stability", "robustness", "tune"):
        text = (site / "api" / f"{layer}.html").read_text()
        assert f'id="mrrsim.{layer}.' in text, f"api/{layer}.html documents nothing of mrrsim.{layer}"
    assert "Parameters" in (site / "api" / "fuzzy.html").read_text()
    # a pydantic model's fields, rendered as its Parameters from their descriptions (docs/conf.py)
    assert "the registered controller type" in (site / "api" / "control.html").read_text()


def test_every_gallery_example_ran_and_its_figure_is_on_its_page(site):
    """Each example's page holds its printed output and its first figure, a PNG that exists."""
    examples = sorted(GALLERY.glob("plot_*.py"))
    assert len(examples) >= 7
    for example in examples:
        page = (site / "auto_examples" / example.with_suffix(".html").name).read_text()
        figure = f"sphx_glr_{example.stem}_001.png"
        assert figure in page, f"{example.name}: no figure on its page"
        assert (site / "_images" / figure).stat().st_size > 5000, figure
        assert "sphx-glr-script-out" in page, f"{example.name}: no output on its page"
    times = (site.parents[1] / "sg_execution_times.rst").read_text()
    for example in examples:
        assert example.name in times


@pytest.fixture(scope="session")
def chromium_path() -> str:
    """chromium's path, looked for before the site is built (requested before ``site``)."""
    return chromium()


def test_the_home_page_and_a_gallery_page_render_in_chromium(chromium_path, site):
    """A local server, a real browser: the home page's title and navigation, and a gallery page
    whose figure has loaded (a decoded image, not a broken one)."""
    path = chromium_path
    from playwright.sync_api import sync_playwright

    SHOTS.mkdir(parents=True, exist_ok=True)
    with RangeServer({"/": site}) as server:
        url = server.origin
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=path)
            page = browser.new_page(viewport=VIEWPORT)
            errors = []
            page.on("pageerror", lambda error: errors.append(str(error)))
            page.goto(f"{url}/index.html")
            assert page.title().startswith("mrrsim")
            nav = page.locator(".sidebar-tree")
            for entry in ("Getting started", "Gallery", "User guide", "API reference", "mrrsim architecture"):
                assert nav.get_by_role("link", name=entry, exact=True).first.is_visible(), entry
            page.screenshot(path=SHOTS / "docs_home.png")
            nav.get_by_role("link", name="Gallery", exact=True).first.click()
            page.get_by_text("An IT2 system with each inference engine").first.click()
            page.wait_for_load_state("load")
            assert page.url.endswith("auto_examples/plot_1_engines.html")
            figure = page.locator("img.sphx-glr-single-img, img.sphx-glr-multi-img").first
            figure.scroll_into_view_if_needed()
            assert figure.evaluate("img => img.complete && img.naturalWidth") > 100
            page.screenshot(path=SHOTS / "docs_gallery.png", full_page=False)
            assert not errors, errors
            browser.close()


def test_every_shown_command_is_run_or_marked_with_a_reason():
    """Each console or python block of the pages is run by the next test, or says who runs it,
    or says why not; at most 10 commands are not run, and a python block marked a fragment is a
    fragment of code, not a command."""
    not_run = 0
    for where, language, text, marker in shown():
        if marker is None:
            continue
        if match := NOT_RUN.fullmatch(marker):
            assert language == "console" and len(match.group(1)) > 20, f"{where}: say why it is not run"
            not_run += len(commands(text))
        elif match := RUN_BY.fullmatch(marker):
            runner = RUN_ELSEWHERE.get(match.group(1))
            assert runner, f"{where}: unknown runner {match.group(1)!r}; known: {list(RUN_ELSEWHERE)}"
            expected = f"pip install '.[docs]' && {BUILD}" if runner == "docs-build" else readme_command(runner)
            assert commands(text) == [expected], f"{where}: not the command {match.group(1)} runs"
        else:
            assert FRAGMENT.fullmatch(marker) and language == "python", f"{where}: unknown marker {marker}"
    assert not_run <= MAX_NOT_RUN, f"{not_run} commands are not run (at most {MAX_NOT_RUN})"


#: Each page's python fragments, in page order: (page, the fragments joined as one script).
FRAGMENTS = [
    (page, "\n\n".join(text for _, language, text, marker in blocks_of if language == "python" and marker and FRAGMENT.fullmatch(marker)))
    for page, blocks_of in itertools.groupby(shown(), key=lambda block: block[0].split(":")[0])
]
FRAGMENTS = [(page, script) for page, script in FRAGMENTS if script]


def test_every_page_has_its_fragments_checked():
    """The selection below is not empty: the controller page's three fragments are in it."""
    assert any(page.endswith("writing-a-controller.md") and script.count("from mrrsim.control import") == 3 for page, script in FRAGMENTS)


@pytest.mark.parametrize(("page", "script"), FRAGMENTS, ids=[page for page, _ in FRAGMENTS])
def test_a_page_s_fragments_run_as_shown_in_page_order(page, script, tmp_path):
    """A page's python fragments, pasted in order into one script as a reader would, imports
    included, run: nothing they use comes from outside what they show."""
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=environment(), capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, f"{page}: {done.stderr[-3000:]}"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    """A working directory holding what the pages' commands name: configs/ and examples/."""
    path = tmp_path_factory.mktemp("doc-commands")
    ignore = shutil.ignore_patterns("logs", "__pycache__")
    for name in ("configs", "examples"):
        shutil.copytree(ROOT / name, path / name, ignore=ignore)
    return path


#: A command the shell would pass to mrrsim as its words alone: no pipe, redirection, list or expansion.
PLAIN_MRRSIM = re.compile(r"mrrsim [^|&;<>$`*?()]*")


@pytest.mark.parametrize(("where", "language", "text"), TO_RUN, ids=[where for where, *_ in TO_RUN])
def test_a_shown_command_runs(where, language, text, workdir, monkeypatch):
    """Every unmarked block, as shown: a console block's commands in turn, and a python block as a
    script, each in a directory holding configs/ and examples/. A plain ``mrrsim …`` command (its
    words as the shell splits them, nothing else for the shell to do) runs through the console
    script's entry point in this process (tests/cli_runner.py), and again through the shell if it
    fails there; any other through the shell."""
    steps = [["bash", "-c", command] for command in commands(text)] if language == "console" else [[sys.executable, "-c", text]]
    assert steps, f"{where}: a console block without a $ command"
    monkeypatch.setenv("MPLBACKEND", "Agg")
    for step in steps:
        done = None
        if step[0] == "bash" and PLAIN_MRRSIM.fullmatch(step[-1]):
            done = in_process(shlex.split(step[-1])[1:], cwd=workdir)
        if done is None or done.returncode != 0:  # the shell's verdict: a plugin of the same name as one
            # an earlier test imported from elsewhere fails in this process, not in a fresh one
            done = subprocess.run(step, cwd=workdir, env=environment(), capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, f"{where}: {step[-1][:200]}\n{done.stderr[-3000:]}"
