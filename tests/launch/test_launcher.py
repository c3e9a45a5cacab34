"""iauv_tools.launch.launcher: a process is stopped with SIGINT once, then SIGTERM after its grace time,
its whole group; stop_all interrupts every process before it waits for any."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

from iauv_tools.launch.launcher import NodeProcess, stop_all

pytestmark = pytest.mark.process

# A child that notes each signal it gets (with the time) in its log and exits `linger` seconds after the
# first SIGINT, or, given another child's log, once that one has noted its SIGINT; one started with
# "ignore" notes SIGINT and stays, to exit only on SIGTERM.
CHILD = """
import pathlib, signal, sys, time
linger, ignore = float(sys.argv[1]), sys.argv[2] == "ignore"
other = pathlib.Path(sys.argv[3]) if len(sys.argv) > 3 else None
def note(name):
    print(name, time.monotonic(), flush=True)
def on_int(*_):
    note("INT")
    if not ignore:
        time.sleep(linger)
        while other is not None and "INT" not in other.read_text():
            time.sleep(0.01)
        note("EXIT")
        sys.exit(0)
def on_term(*_):
    note("TERM")
    sys.exit(0)
signal.signal(signal.SIGINT, on_int)
signal.signal(signal.SIGTERM, on_term)
note("READY")
while True:
    time.sleep(0.01)
"""


def started(
    tmp_path: Path, name: str, linger: float, ignore: bool = False, until_interrupted: NodeProcess | None = None
) -> NodeProcess:
    """A CHILD, up and waiting for its signals; with `until_interrupted` it exits on SIGINT only once that
    one has been interrupted too."""
    command = [sys.executable, "-c", CHILD, str(linger), "ignore" if ignore else "exit"]
    if until_interrupted is not None:
        command.append(str(until_interrupted.log))
    process = NodeProcess(name, command, tmp_path / f"{name}.log")
    process.start({})
    deadline = time.monotonic() + 60.0
    while "READY" not in process.log.read_text():
        assert time.monotonic() < deadline and process.exit_code() is None, "the child never came up"
        time.sleep(0.01)
    return process


def noted(process: NodeProcess) -> list[tuple[str, float]]:
    return [(name, float(at)) for name, at in (line.split() for line in process.log.read_text().splitlines())]


def test_an_interrupted_process_gets_one_sigint_and_stop_waits_for_its_exit(tmp_path: Path) -> None:
    process = started(tmp_path, "child", linger=0.5)
    process.interrupt()
    process.interrupt()  # once only: a second SIGINT would break into the process's shutdown
    assert process.expected_exit and process.exit_code() is None  # still lingering
    process.stop()
    assert process.exit_code() == 0
    assert [name for name, _ in noted(process)] == ["READY", "INT", "EXIT"]


def test_a_process_that_ignores_sigint_gets_sigterm_after_its_grace_time(tmp_path: Path) -> None:
    process = started(tmp_path, "stubborn", linger=0.0, ignore=True)
    process.stop(timeout=0.3)
    assert process.exit_code() == 0
    _, (int_name, interrupted), (term_name, terminated) = noted(process)
    assert (int_name, term_name) == ("INT", "TERM")
    assert terminated - interrupted >= 0.3  # the grace time counts from the SIGINT


def test_stop_all_interrupts_every_process_before_it_waits_for_one(tmp_path: Path) -> None:
    """The first exits on SIGINT only once the second has had its SIGINT: stopped one after the other,
    it would wait its whole grace time and get SIGTERM instead."""
    second = started(tmp_path, "second", linger=0.0)
    first = started(tmp_path, "first", linger=0.0, until_interrupted=second)
    stop_all([first, second])
    assert first.exit_code() == 0 and second.exit_code() == 0
    assert [name for name, _ in noted(first)] == ["READY", "INT", "EXIT"]  # no SIGTERM: side by side
    assert [name for name, _ in noted(second)] == ["READY", "INT", "EXIT"]


def test_a_process_never_started_or_already_gone_stops_quietly(tmp_path: Path) -> None:
    NodeProcess("never", [sys.executable, "-c", "pass"], tmp_path / "never.log").stop()
    gone = NodeProcess("gone", [sys.executable, "-c", "pass"], tmp_path / "gone.log")
    gone.start({})
    gone.process.wait(60.0)
    gone.stop()
    assert gone.exit_code() == 0 and gone.expected_exit
