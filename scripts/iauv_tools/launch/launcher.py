"""Starting the stack's processes in place of launch files: parameter files, the namespace, sim time,
one log per process, and a clean shutdown (SIGINT, then SIGTERM, then SIGKILL, to the whole group).
Each process is in a session of its own and gets SIGTERM if the orchestrator dies without stopping it
(iauv_tools.parent_death)."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from iauv_common.contract import NAMESPACE

from iauv_tools import environment
from iauv_tools.parent_death import terminated_with_parent


@dataclass
class NodeProcess:
    name: str
    command: list[str]
    log: Path
    process: subprocess.Popen | None = None
    expected_exit: bool = False
    exit_meanings: dict[int, str] = field(default_factory=dict)  # exit status -> what it says, for the user
    handle: IO[str] | None = field(default=None, repr=False)
    interrupted_at: float | None = None  # [s, monotonic] when interrupt() sent SIGINT

    def start(self, env: dict[str, str]) -> None:
        self.log.parent.mkdir(parents=True, exist_ok=True)
        self.handle = open(self.log, "w")  # noqa: SIM115 - the process writes it until stop()
        self.process = subprocess.Popen(
            self.command,
            stdout=self.handle,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
            preexec_fn=terminated_with_parent(),  # SIGTERM if the orchestrator dies without stopping it
        )

    def exit_code(self) -> int | None:
        return None if self.process is None else self.process.poll()

    def signal(self, sig: signal.Signals) -> None:
        """Send `sig` to the process's group (a fault injection, or a stop)."""
        if self.process is not None and self.process.poll() is None:
            with contextlib.suppress(ProcessLookupError):  # the group went since the poll
                os.killpg(self.process.pid, sig)

    def interrupt(self) -> None:
        """SIGINT to the whole group, once (the nodes' KeyboardInterrupt path): the first step of stop(),
        taken apart where a process must begin to stop before others are stopped."""
        if self.process is None or self.interrupted_at is not None:
            return
        self.expected_exit = True
        self.interrupted_at = time.monotonic()
        self.signal(signal.SIGINT)

    def stop(self, timeout: float = 10.0) -> None:
        """Until the process has exited: SIGINT (unless interrupt() sent it), `timeout` [s] after it
        SIGTERM, then SIGKILL, to the whole group, 5 s apart."""
        if self.process is None:
            return
        self.interrupt()
        waits = ((None, self.interrupted_at + timeout - time.monotonic()), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0))
        for sig, wait in waits:
            if sig is not None:
                self.signal(sig)
            try:
                self.process.wait(max(0.0, wait))
                break
            except subprocess.TimeoutExpired:
                continue
        if self.handle is not None:
            self.handle.close()


def stop_all(processes: list[NodeProcess]) -> None:
    """Interrupt them all at once, then stop each (NodeProcess.stop): they stop side by side, each with
    its own grace time. One that must stop before the others (the simulator before the stack it ticks)
    is interrupted by the caller first, and the caller waits for what it must see of it."""
    for process in processes:
        process.interrupt()
    for process in processes:
        process.stop()


def ros_arguments(parameter_files: list[Path], sim_time: bool = True) -> list[str]:
    """--ros-args for a process of the stack: the namespace, sim time (not for the simulator, which keeps
    the time itself), its parameter files."""
    arguments = ["--ros-args", "-r", f"__ns:={NAMESPACE}"] + (["-p", "use_sim_time:=true"] if sim_time else [])
    for path in parameter_files:
        arguments += ["--params-file", str(path)]
    return arguments


def node_process(
    package: str, executable: str, name: str, parameter_files: list[Path], logs: Path, sim_time: bool = True
) -> NodeProcess:
    """One installed executable of a package."""
    command = [str(environment.INSTALL / "lib" / package / executable), *ros_arguments(parameter_files, sim_time)]
    return NodeProcess(name, command, logs / f"{name}.log")


def container_process(name: str, nodes: list[str], parameter_files: list[Path], logs: Path) -> NodeProcess:
    """Several node classes (package.module:Class) in one process and one executor (iauv_common's container)."""
    command = [str(environment.INSTALL / "lib" / "iauv_common" / "container"), *nodes, *ros_arguments(parameter_files)]
    return NodeProcess(name, command, logs / f"{name}.log")


def first_unexpected_exit(processes: list[NodeProcess]) -> str | None:
    """The first unexpected exit among the processes, as a sentence, or None."""
    for process in processes:
        code = process.exit_code()
        if code is not None and not process.expected_exit:
            meaning = f": {process.exit_meanings[code]}" if code in process.exit_meanings else ""
            return f"{process.name} exited with code {code}{meaning} (log: {process.log})"
    return None
