"""iauv_tools.launch.launcher: a process is stopped with SIGINT once, then SIGTERM after its grace time,
its whole group; stop_all interrupts every process before it waits for any; a process gets SIGTERM when
the orchestrator that started it dies."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from iauv_tools.environment import REPO
from iauv_tools.launch.launcher import NodeProcess, stop_all

pytestmark = pytest.mark.process

# A child that notes each signal it gets (with the time, CLOCK_MONOTONIC, the parent's clock too) in its
# log and exits on its first SIGINT, or, given a file, once the file holds INT (another child's log once
# it was interrupted, or a release the test writes); one started with "ignore" notes SIGINT and stays, to
# exit only on SIGTERM.
CHILD = """
import pathlib, signal, sys, time
ignore = sys.argv[1] == "ignore"
other = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
def note(name):
    print(name, time.monotonic(), flush=True)
def on_int(*_):
    note("INT")
    if not ignore:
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


def started(tmp_path: Path, name: str, ignore: bool = False, exit_after: Path | None = None) -> NodeProcess:
    """A CHILD, up and waiting for its signals; with `exit_after` it exits on SIGINT only once that file
    holds INT."""
    command = [sys.executable, "-c", CHILD, "ignore" if ignore else "exit"]
    if exit_after is not None:
        command.append(str(exit_after))
    process = NodeProcess(name, command, tmp_path / f"{name}.log")
    process.start({})
    wait_for_note(process, "READY")
    return process


def wait_for_note(process: NodeProcess, name: str) -> None:
    deadline = time.monotonic() + 60.0
    while name not in process.log.read_text():
        assert time.monotonic() < deadline, f"{process.name} never noted {name}"
        time.sleep(0.01)


def noted(process: NodeProcess) -> list[tuple[str, float]]:
    return [(name, float(at)) for name, at in (line.split() for line in process.log.read_text().splitlines())]


def test_an_interrupted_process_gets_one_sigint_and_stop_waits_for_its_exit(tmp_path: Path) -> None:
    release = tmp_path / "release"
    release.write_text("")
    process = started(tmp_path, "child", exit_after=release)
    process.interrupt()
    assert process.expected_exit and process.exit_code() is None  # interrupt() does not wait
    wait_for_note(process, "INT")  # in its shutdown, where a second SIGINT would break in: none comes
    process.interrupt()
    release.write_text("INT")
    process.stop()
    assert process.exit_code() == 0
    assert [name for name, _ in noted(process)] == ["READY", "INT", "EXIT"]


def test_a_process_that_ignores_sigint_gets_sigterm_after_its_grace_time(tmp_path: Path) -> None:
    process = started(tmp_path, "stubborn", ignore=True)
    process.stop(timeout=0.3)
    assert process.exit_code() == 0
    _, (int_name, _), (term_name, terminated) = noted(process)
    assert (int_name, term_name) == ("INT", "TERM")  # Python runs pending handlers in signal-number order
    assert terminated - process.interrupted_at >= 0.3  # the grace time counts from the SIGINT


def test_stop_all_interrupts_every_process_before_it_waits_for_one(tmp_path: Path) -> None:
    """The first exits on SIGINT only once the second has had its SIGINT: stopped one after the other,
    it would wait its whole grace time and get SIGTERM instead."""
    second = started(tmp_path, "second")
    first = started(tmp_path, "first", exit_after=second.log)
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


# An orchestrator that starts one CHILD and is then killed outright (SIGKILL: it stops nothing).
ORCHESTRATOR = """
import sys, time
from pathlib import Path
from iauv_tools.launch.launcher import NodeProcess
child = NodeProcess("child", [sys.executable, "-c", sys.argv[1], "exit"], Path(sys.argv[2]))
child.start({})
while True:
    time.sleep(1)
"""


def test_a_process_gets_sigterm_when_the_orchestrator_that_started_it_is_killed(tmp_path: Path) -> None:
    """It is in a session of its own, which no signal to the orchestrator's group reaches: without
    iauv_tools.parent_death it ran on, orphaned, in the mission's domain."""
    log = tmp_path / "child.log"
    log.touch()  # read by wait_for_note until the orchestrator opens it for its child
    orchestrator = subprocess.Popen([sys.executable, "-c", ORCHESTRATOR, CHILD, str(log)], cwd=REPO)
    child = NodeProcess("child", [], log)  # the one the orchestrator started, for wait_for_note
    wait_for_note(child, "READY")
    orchestrator.kill()
    orchestrator.wait()
    wait_for_note(child, "TERM")
