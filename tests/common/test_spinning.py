"""iauv_common.ros.spinning: a node process that is stopped delivers what it published to a reader
that runs behind (its publishers flushed before they go), and gives up on a reader that never reads."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from iauv_common.ros.spinning import FLUSH_TIMEOUT

pytestmark = pytest.mark.process

REPO = Path(__file__).resolve().parents[2]
BURST = 300  # below the 512 messages a shared-memory port holds: nothing is lost before the stop
# How long the publisher of the first test may wait for its reader: far beyond the test's own 0.5 s, so
# that a test process the scheduler leaves out for a while on a loaded machine still resumes the reader
# in time.
PATIENT_FLUSH = 60.0  # [s]


def start(*arguments: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tests.support.burst", *arguments],
        cwd=REPO,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def burst_into_a_stalled_reader(flush_timeout: float = FLUSH_TIMEOUT) -> tuple[subprocess.Popen, subprocess.Popen]:
    """A reader that matched the publisher and took its first message, then stopped (SIGSTOP, as a
    process the scheduler leaves out); a burst published into it; the publisher, which waits for its
    readers at most `flush_timeout` [s], asked to stop (SIGINT, as the orchestrator stops the simulator)."""
    reader = start("count")
    publisher = start("publish", str(BURST), str(flush_timeout))
    assert publisher.stdout.readline().strip() == "started"
    assert reader.stdout.readline().strip() == "primed"
    reader.send_signal(signal.SIGSTOP)
    publisher.stdin.write("go\n")
    publisher.stdin.flush()
    assert publisher.stdout.readline().strip() == f"published {BURST}"
    publisher.send_signal(signal.SIGINT)
    return reader, publisher


def stop(*processes: subprocess.Popen) -> None:
    for process in processes:
        process.send_signal(signal.SIGCONT)
        process.kill()
        process.wait()


def count_of(reader: subprocess.Popen) -> int:
    reader.send_signal(signal.SIGINT)
    out, _ = reader.communicate(timeout=30)
    return int(out.split()[-1])


def test_a_stopped_publisher_waits_until_a_reader_that_runs_behind_has_everything() -> None:
    reader, publisher = burst_into_a_stalled_reader(PATIENT_FLUSH)
    try:
        # The flushing publisher is still there while its reader stalls. Without the flush it exits
        # when its shutdown is done, read or not, and takes along what the reader has not read (in 2
        # runs of 3 here, 261 and 273 of the 300 arrived). The stall stays under a second: longer ones
        # lose messages in Fast DDS's shared-memory transport whatever the writer does.
        with pytest.raises(subprocess.TimeoutExpired):
            publisher.wait(timeout=0.5)
        reader.send_signal(signal.SIGCONT)
        assert publisher.wait(timeout=30) == 0
        assert "not yet acknowledged" not in publisher.stderr.read()
        assert count_of(reader) == BURST
    finally:
        stop(publisher, reader)


def test_a_publisher_gives_up_on_a_reader_that_never_reads_and_says_so() -> None:
    reader, publisher = burst_into_a_stalled_reader()
    try:
        started = time.monotonic()
        assert publisher.wait(timeout=30) == 0
        assert time.monotonic() - started >= FLUSH_TIMEOUT * 0.9
        assert "not yet acknowledged by every reader on /burst" in publisher.stderr.read()
    finally:
        stop(publisher, reader)


def test_sigterm_stops_a_node_that_nothing_wakes() -> None:
    """A node with no subscription and no reader is woken by nothing; the executor's bounded wait still
    lets the signal through, and the process exits cleanly."""
    publisher = start("publish", str(BURST))
    try:
        assert publisher.stdout.readline().strip() == "started"
        publisher.send_signal(signal.SIGTERM)
        assert publisher.wait(timeout=30) == 0
    finally:
        stop(publisher)
