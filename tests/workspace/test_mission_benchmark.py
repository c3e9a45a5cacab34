"""`scripts/iauv bench mission` names each process's CPU time by the process (benchmarks.mission)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from benchmarks.mission import sample_processes

pytestmark = pytest.mark.process

RECORDER_LIKE = "import time\nwhile True: sum(range(10000))  # iauv_tools.bags.recorder, as named\n"


def test_a_process_that_exited_keeps_its_name_and_its_cpu_time() -> None:
    child = subprocess.Popen([sys.executable, "-c", RECORDER_LIKE])
    try:
        cpu: dict[int, tuple[str, float]] = {}
        deadline = time.monotonic() + 60.0
        while (cpu.get(child.pid, ("", 0.0))[1] <= 0.0) and time.monotonic() < deadline:
            sample_processes(os.getpid(), cpu)
            time.sleep(0.05)
        name, running = cpu[child.pid]
        assert name == "recorder" and running > 0.0
        os.kill(child.pid, signal.SIGKILL)
        os.waitid(os.P_PID, child.pid, os.WEXITED | os.WNOWAIT)  # exited, not reaped: a zombie
        with open(f"/proc/{child.pid}/cmdline", "rb") as command_line:
            assert command_line.read() == b""  # what the name was taken from is gone
        sample_processes(os.getpid(), cpu)
        assert cpu[child.pid][0] == "recorder" and cpu[child.pid][1] >= running
    finally:
        child.kill()
        child.wait()
