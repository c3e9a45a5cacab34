"""Starting the stack's processes in place of launch files: parameters from YAML, the namespace, sim
time, one log per process, and a clean shutdown (SIGINT, then SIGTERM, then SIGKILL)."""

from __future__ import annotations

import os
import signal
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from iauv_tools import environment

NAMESPACE = "/iauv"


@dataclass
class NodeProcess:
    name: str
    command: list[str]
    log: Path
    process: subprocess.Popen | None = None
    expected_exit: bool = False
    handle: Any = field(default=None, repr=False)

    def start(self, env: dict[str, str]) -> None:
        self.log.parent.mkdir(parents=True, exist_ok=True)
        self.handle = open(self.log, "w")  # noqa: SIM115 - the process writes it until stop()
        self.process = subprocess.Popen(
            self.command, stdout=self.handle, stderr=subprocess.STDOUT, env=env, start_new_session=True
        )

    def exit_code(self) -> int | None:
        return None if self.process is None else self.process.poll()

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


def write_parameters(path: Path, node: str, parameters: dict[str, Any]) -> Path:
    """A ROS 2 parameter file for /iauv/<node>."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({f"{NAMESPACE}/{node}": {"ros__parameters": parameters}}, sort_keys=False))
    return path


def node_process(package: str, executable: str, node: str, parameter_file: Path | None, logs: Path) -> NodeProcess:
    command = [
        str(environment.INSTALL / "lib" / package / executable),
        "--ros-args",
        "-r",
        f"__ns:={NAMESPACE}",
        "-p",
        "use_sim_time:=true",
    ]
    if parameter_file is not None:
        command += ["--params-file", str(parameter_file)]
    return NodeProcess(node, command, logs / f"{node}.log")


def stop_all(processes: list[NodeProcess]) -> None:
    """Stop in reverse start order (the recorder, started first, last), each in parallel with its
    signal's grace time."""
    for process in reversed(processes):
        process.stop()


def first_unexpected_exit(processes: list[NodeProcess]) -> str | None:
    """The first unexpected exit among the processes, as a sentence, or None."""
    for process in processes:
        code = process.exit_code()
        if code is not None and not process.expected_exit:
            return f"{process.name} exited with code {code} (log: {process.log})"
    return None
