"""iauv_tools.parent_death: a child started with terminated_with_parent() gets SIGTERM when its parent
dies (SIGKILL: it could stop nothing), in a session of its own; one started without it outlives its
parent (what the orchestrator's children did); a child whose parent is already gone when it asks
exits at once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from iauv_tools.environment import REPO
from iauv_tools.parent_death import PARENT_GONE_STATUS

pytestmark = pytest.mark.process

# A child that notes READY and then each SIGTERM it gets in the file it is given, and exits on SIGTERM.
CHILD = """
import pathlib, signal, sys, time
log = pathlib.Path(sys.argv[1])
def on_term(*_):
    log.write_text(log.read_text() + "TERM\\n")
    sys.exit(0)
signal.signal(signal.SIGTERM, on_term)
log.write_text("READY\\n")
while True:
    time.sleep(0.01)
"""
# A parent that starts CHILD in a session of its own (with the request when told "watched"), prints
# the child's pid and waits to be killed.
PARENT = """
import subprocess, sys, time
from iauv_tools.parent_death import terminated_with_parent
child, log, watched = sys.argv[1], sys.argv[2], sys.argv[3] == "watched"
extra = {"preexec_fn": terminated_with_parent()} if watched else {}
process = subprocess.Popen([sys.executable, "-c", child, log], start_new_session=True, **extra)
print(process.pid, flush=True)
while True:
    time.sleep(1)
"""
WAIT = 60.0  # [s] for a note of the child's; generous for a loaded machine


def alive(pid: int) -> bool:
    """Whether `pid` runs (a zombie, exited but not yet reaped by its new parent, does not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"


def wait_until(condition: Callable[[], bool], what: str) -> None:
    deadline = time.monotonic() + WAIT
    while not condition():
        assert time.monotonic() < deadline, what
        time.sleep(0.02)


def orphaned_child(tmp_path: Path, watched: bool) -> tuple[int, Path]:
    """Start PARENT, wait until its CHILD is ready, SIGKILL the parent: the child's pid and its log."""
    log = tmp_path / "child.log"
    parent = subprocess.Popen(
        [sys.executable, "-c", PARENT, CHILD, str(log), "watched" if watched else "unwatched"],
        stdout=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    child = int(parent.stdout.readline())
    wait_until(lambda: log.is_file() and "READY" in log.read_text(), "the child never got ready")
    parent.kill()
    parent.wait()
    return child, log


def test_a_watched_child_gets_sigterm_when_its_parent_is_killed_and_exits(tmp_path: Path) -> None:
    child, log = orphaned_child(tmp_path, watched=True)
    wait_until(lambda: "TERM" in log.read_text(), "the child got no SIGTERM when its parent died")
    wait_until(lambda: not alive(child), "the child still runs after its SIGTERM")


def test_an_unwatched_child_outlives_its_killed_parent(tmp_path: Path) -> None:
    child, log = orphaned_child(tmp_path, watched=False)
    try:
        time.sleep(1.0)  # had it been watched, its SIGTERM would have come by now (the kernel sends it at once)
        assert alive(child) and "TERM" not in log.read_text()
    finally:
        os.kill(child, signal.SIGKILL)


def test_a_child_whose_parent_is_gone_when_it_asks_exits_at_once() -> None:
    # The request made in a process other than its creator's child: its parent is not the creator, as for
    # a child whose parent died between the fork and the request.
    asks = "from iauv_tools.parent_death import terminated_with_parent; terminated_with_parent()(); print('ran on')"
    result = subprocess.run([sys.executable, "-c", asks], capture_output=True, text=True, cwd=REPO, timeout=60)
    assert result.returncode == PARENT_GONE_STATUS and "ran on" not in result.stdout, result
