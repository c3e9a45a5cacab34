"""Starting the stack's processes in place of launch files: parameter files, the namespace, sim time,
one log per process, and a clean shutdown (SIGINT, then SIGTERM, then SIGKILL, to the whole group)."""

from __future__ import annotations

import os
import signal
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from iauv_common.contract import NAMESPACE

from iauv_tools import environment


@dataclass
class NodeProcess:
    name: str
    command: list[str]
    log: Path
    process: subprocess.Popen | None = None
    expected_exit: bool = False
    exit_meanings: dict[int, str] = field(default_factory=dict)  # exit status -> what it says, for the user
    handle: IO[str] | None = field(default=None, repr=False)

    def start(self, env: dict[str, str]) -> None:
        self.log.parent.mkdir(parents=True, exist_ok=True)
        self.handle = open(self.log, "w")  # noqa: SIM115 - the process writes it until stop()
        self.process = subprocess.Popen(
            self.command, stdout=self.handle, stderr=subprocess.STDOUT, env=env, start_new_session=True
        )

    def exit_code(self) -> int | None:
        return None if self.process is None else self.process.poll()

    def signal(self, sig: signal.Signals) -> None:
        """Send `sig` to the process's group (a fault injection, or a stop)."""
        if self.process is not None and self.process.poll() is None:
            os.killpg(self.process.pid, sig)

    def stop(self, timeout: float = 10.0) -> None:
        """SIGINT (the nodes' KeyboardInterrupt path), then SIGTERM, then SIGKILL, to the whole group."""
        if self.process is None:
            return
        self.expected_exit = True
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
            if self.process.poll() is not None:
                break
            try:
                os.killpg(self.process.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.process.wait(wait)
            except subprocess.TimeoutExpired:
                continue
        if self.handle is not None:
            self.handle.close()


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


def stop_all(processes: list[NodeProcess]) -> None:
    """Stop in reverse start order, each with its signal's grace time."""
    for process in reversed(processes):
        process.stop()


def first_unexpected_exit(processes: list[NodeProcess]) -> str | None:
    """The first unexpected exit among the processes, as a sentence, or None."""
    for process in processes:
        code = process.exit_code()
        if code is not None and not process.expected_exit:
            meaning = f": {process.exit_meanings[code]}" if code in process.exit_meanings else ""
            return f"{process.name} exited with code {code}{meaning} (log: {process.log})"
    return None
