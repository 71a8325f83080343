"""Faults that lose nothing, each made real: a ``mrrsim run`` killed with SIGKILL, a file system
that is full before the run or fills during it (a tmpfs, mounted for the test), a read-only one,
and sweeps killed mid-way. The oracles are independent of the code under test: the same runs
made again without the fault, the ``mcap`` library's indexed reader, Rerun's ``rrd verify``, and
the kernel's own errors."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from mrrsim.analysis import Window, metrics
from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.experiment.recording import recording_stem
from mrrsim.record import Block, RunEnd
from mrrsim.record.files import OutputError
from mrrsim.record.reader import read_run
from mrrsim.record.recover import recover_run, rrd_intact
from mrrsim.resources import configs_dir
from mrrsim.sweep import run_sweep
from mrrsim.record import RunHeader
from mrrsim.record.channels import channel_fields
from mrrsim.robot import build, link_frames
from mrrsim.experiment.build import robot_description

PAPER = configs_dir() / "paper_handtuned.yaml"
MRRSIM = Path(sys.executable).with_name("mrrsim")
TWO = "controllers=[{name: PD, type: pd}, {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}]"
ONE_ROBOT = ["--set", "robots=[parallel]", "--set", TWO]
TRACE_FIELDS = ("t", "q", "qd", "q_meas", "q_d", "qd_d", "tau", "tau_cmd", "tau_d")


def _start(*args: str) -> subprocess.Popen:
    return subprocess.Popen([str(MRRSIM), *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(predicate, what: str, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {what}")


def _checkpoint(directory: Path) -> float:
    try:
        return json.loads((directory / "results.json").read_text()).get("checkpoint", {}).get("simulated_s", 0.0)
    except (OSError, ValueError):
        return 0.0


def _rrd_verify(path: Path) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "rerun", "rrd", "verify", str(path)]
    return subprocess.run(command, capture_output=True, text=True, env={**os.environ, "CI": "1"}, check=False)


def _same_runs(seconds: float) -> dict[str, object]:
    """The killed suite's runs made again, uninterrupted, for ``seconds``: controller -> RunResult."""
    config = load_experiment(PAPER, ["robots=[parallel]", TWO, f"sim.duration={seconds}"])
    return {r.controller: r for r in run_suite(config, progress=False)}


@pytest.mark.slow
def test_a_killed_run_reads_plots_and_recovers_up_to_its_last_block(tmp_path):
    """SIGKILL 3 s (simulated) into a 600 s suite: results.json holds the metrics to the last checkpoint, each
    MCAP reads (streaming) up to its last flushed block, equal tick by tick to the same runs made
    without the kill; ``mrrsim plot`` draws from them; ``mrrsim recover`` gives every MCAP its
    summary (mcap's indexed reader) and every .rrd its footer (rerun rrd verify)."""
    logs = tmp_path / "logs"
    process = _start(
        "run",
        str(PAPER),
        "--quiet",
        "--logs",
        str(logs),
        *ONE_ROBOT,
        "--set",
        "sim.duration=600",
        "--set",
        "record.block_ticks=100",
    )
    _wait_for(lambda: any(_checkpoint(d) >= 2.9 for d in logs.glob("*")), "three checkpoints")
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    assert process.returncode == -signal.SIGKILL
    (directory,) = logs.iterdir()
    document = json.loads((directory / "results.json").read_text())
    reached = document["checkpoint"]["simulated_s"]
    ticks = round(reached / 0.01) + 1
    assert document["complete"] is False and ticks % 100 == 0 and len(document["runs"]) == 2
    again = _same_runs(ticks * 0.01)  # ticks 0 .. ticks-1
    for entry in document["runs"]:
        want = metrics(again[entry["controller"]].trace, Window(0.0, None))
        assert entry["failed"] and "last checkpoint" in entry["failure"] and entry["partial"]["samples"] == ticks
        np.testing.assert_allclose(entry["partial"]["mse_deg2"], want.mse_deg2, rtol=1e-12)
        np.testing.assert_allclose(entry["partial"]["rms_torque_nm"], want.rms_torque, rtol=1e-12)

    recorded = {}
    for controller, result in again.items():
        back = read_run(Path(f"{recording_stem(directory, 'parallel', controller)}.mcap"))
        n = len(back.trace)
        assert back.torn and not back.complete and n % 100 == 0 and n >= ticks  # the kill may follow a write
        for name in TRACE_FIELDS:
            np.testing.assert_array_equal(getattr(back.trace, name)[:ticks], getattr(result.trace, name)[:ticks], name)
        recorded[controller] = n

    plot = subprocess.run(
        [str(MRRSIM), "plot", str(directory), "--out", str(tmp_path / "figs")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert plot.returncode == 0 and plot.stderr.count("has no summary") == 2, plot.stderr
    assert len(list((tmp_path / "figs").glob("*.png"))) == 5  # effort and errors per joint, Θ
    assert not any(rrd_intact(p) for p in directory.glob("*.rrd"))  # torn: no footer

    recover = subprocess.run(
        [str(MRRSIM), "recover", str(directory), "--quiet"], capture_output=True, text=True, check=False
    )
    assert recover.returncode == 0 and "4 of 4 recordings rewritten" in recover.stdout, recover.stdout + recover.stderr
    for controller, n in recorded.items():
        path = Path(f"{recording_stem(directory, 'parallel', controller)}.mcap")
        with path.open("rb") as stream:
            summary = make_reader(stream).get_summary()
        assert summary.statistics.message_count == 3 * n + n + 1  # 3 channels, the link frames, the scene
        back = read_run(path)
        assert back.torn is None and len(back.trace) == n
        verified = _rrd_verify(path.with_suffix(".rrd"))
        assert verified.returncode == 0, verified.stderr
    assert [r.action for r in recover_run(directory)] == ["intact"] * 4  # a second pass changes nothing


def test_a_disk_too_small_for_the_run_is_refused_before_anything_runs(tmpfs):
    logs = tmpfs("4m")
    done = subprocess.run(
        [str(MRRSIM), "run", str(PAPER), "--quiet", "--logs", str(logs / "logs")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "has 4.0 MiB free, and this job writes about" in done.stderr and "nothing ran" in done.stderr
    assert list((logs / "logs").iterdir()) == []  # no run directory


def test_an_unwritable_logs_directory_is_refused_before_anything_runs(tmpfs):
    read_only = tmpfs("1m", "ro")
    done = subprocess.run(
        [str(MRRSIM), "run", str(PAPER), "--quiet", "--logs", str(read_only / "logs")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and "cannot write to" in done.stderr and "Read-only file system" in done.stderr
    with pytest.raises(OutputError, match="Read-only file system"):
        run_sweep(configs_dir() / "sweeps" / "mn_grid.yaml", out=read_only / "sweep", progress=False)


@pytest.mark.slow
@pytest.mark.parametrize("leave_kib", [0, 4096], ids=["full", "nearly-full"])
def test_a_disk_that_fills_mid_run_stops_the_recordings_once_and_the_run_finishes(tmpfs, leave_kib):
    """Another process fills the disk once recording has begun, to the last byte or to 4 MiB: the
    run says once that recording stopped and why, prints its tables (the same metrics as the run
    made without the fault), exits 3, and prints no warning flood, traceback or panic. With 4 MiB
    left the recorder stops before the disk is full and finishes every file; full, it cannot."""
    disk = tmpfs("64m")
    process = _start(
        "run",
        str(PAPER),
        "--quiet",
        "--no-figures",
        "--logs",
        str(disk / "logs"),
        *ONE_ROBOT,
        "--set",
        "sim.duration=20",
        "--set",
        "record.block_ticks=250",
    )
    _wait_for(lambda: list(disk.glob("logs/*/*.rrd")), "the first recording")
    time.sleep(0.3)
    free = os.statvfs(disk).f_bavail * os.statvfs(disk).f_frsize
    with (disk / "filler").open("wb") as f:
        try:
            f.write(b"\0" * max(0, free - leave_kib * 1024))
        except OSError:
            pass  # full to the last byte
    out, err = process.communicate(timeout=300)
    assert process.returncode == 3, err
    assert err.count("recording stopped at t = ") == 1, err
    for noise in ("Traceback", "WARNING", "Panic", "foxglove", "ERROR"):
        assert noise not in err, err
    (directory,) = (disk / "logs").iterdir()
    want = _same_runs(20.0)
    for controller, result in want.items():  # the table holds the uninterrupted runs' metrics
        assert f"| {controller} | {result.metrics.mse_deg2[0]:.4f} |" in out
    (disk / "filler").unlink()
    if leave_kib:
        assert "every recording is finished up to there" in err
        assert json.loads((directory / "results.json").read_text())["complete"] is True
        for path in directory.glob("*.mcap"):
            with path.open("rb") as stream:
                assert make_reader(stream).get_summary() is not None
    else:
        assert "could not be finished" in err and "results.json could not be written" in err
        assert json.loads((directory / "results.json").read_text())["complete"] is False  # the last checkpoint
        recover = subprocess.run([str(MRRSIM), "recover", str(directory), "--quiet"], capture_output=True, text=True)
        assert recover.returncode == 0, recover.stderr
    for path in directory.glob("*.mcap"):
        back = read_run(path)
        assert back.torn is None and len(back.trace) >= 250 and (len(back.trace) % 250 == 0 or not leave_kib)
        for name in TRACE_FIELDS:
            whole = getattr(want[back.controller].trace, name)
            np.testing.assert_array_equal(getattr(back.trace, name), whole[: len(back.trace)], name)


def test_a_sink_that_hits_a_full_disk_raises_once_naming_its_file_and_logs_nothing(tmpfs, capfd):
    """The MCAP sink on a 256 KiB tmpfs: the kernel's ENOSPC comes back as one OSError naming the
    file, where the foxglove SDK alone logs one warning per message and goes on."""
    from mrrsim.record.mcap_file import McapSink

    disk = tmpfs("256k")
    (result,) = run_suite(
        load_experiment(PAPER, ["robots=[parallel]", "sim.duration=1", "controllers=[{name: PD, type: pd}]"]),
        progress=False,
    )
    model = build(robot_description("parallel"))[0]
    frames = link_frames(model)
    header = RunHeader(
        "parallel / PD", "t/parallel__pd", {"run": {"robot": "parallel"}}, frames, frames.rest_position(model, 0), 1.0
    )
    trace = result.trace
    block = Block(trace.t, channel_fields(trace), frames.sampled(model, trace.t, trace.q, 0, 1))
    sink = McapSink(disk / "run.mcap", header)
    with pytest.raises(OSError) as raised:
        for _ in range(1000):
            sink.write(block)
    assert raised.value.errno == 28 and raised.value.filename == str(disk / "run.mcap")
    sink.close(RunEnd(False, 0, None))  # already closed: nothing more is written or logged
    _, err = capfd.readouterr()
    assert err == ""


def test_a_nested_deferred_interrupt_raises_only_after_the_outermost_block():
    """The run hands each block to its recordings and its checkpoint inside one deferred SIGINT,
    and the recorder defers again inside it: a Ctrl-C landing in the inner block must not skip
    the rest of the outer one (as it did, leaving results.json a block behind the files)."""
    from mrrsim.record.interrupts import deferred_interrupt

    done, before = [], signal.getsignal(signal.SIGINT)  # SIG_IGN where this runs as a background job
    with pytest.raises(KeyboardInterrupt):
        with deferred_interrupt():
            with deferred_interrupt():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)  # the handler runs here
                done.append("inner")
            done.append("outer")
    assert done == ["inner", "outer"]
    assert signal.getsignal(signal.SIGINT) is before
