"""The whole mission, lockstep, 0.25 m/s, ideal sensors, recording on: sim time / wall time and the CPU
each process spends per tick (utime + stime from /proc, sampled every 0.5 s while the simulator runs,
start-up included, over the ticks of the run), and apart from it the CPU the orchestrator spends after
the run on the metrics and figures (it reads the whole bag); then the same mission served live
(`--live`) with an independent protocol client connected (tests/support/foxglove_client, run with
node), to show what the live view costs.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
CLIENT = REPO / "tests" / "support" / "foxglove_client"
TICKS = os.sysconf("SC_CLK_TCK")
NAMES = {"simulator": "simulator", "container": "stack", "recorder": "recorder", "live": "live", "mission": "mission"}


def descendants(root: int) -> list[int]:
    children: dict[int, list[int]] = defaultdict(list)
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parent = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children[parent].append(int(entry.name))
    found, stack = [], [root]
    while stack:
        pid = stack.pop()
        found.append(pid)
        stack += children.get(pid, [])
    return found


def cpu_seconds(pid: int) -> tuple[str, float] | None:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        command = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return None
    fields = stat.rsplit(")", 1)[1].split()
    name = next((label for key, label in NAMES.items() if key in command), "other")
    return name, (int(fields[11]) + int(fields[12])) / TICKS


def sample_processes(root: int, cpu: dict[int, tuple[str, float]]) -> None:
    """The name and CPU time so far of `root` and each of its descendants into `cpu` (by pid). A
    process keeps the name it was first seen with: once it has exited, and until it is reaped, its
    command line reads empty (the stack stops while the simulator still flushes)."""
    for pid in descendants(root):
        sample = cpu_seconds(pid)
        if sample is not None:
            cpu[pid] = (cpu[pid][0] if pid in cpu else sample[0], sample[1])


def simulator_alive(cpu: dict[int, tuple[str, float]]) -> bool:
    return any(name == "simulator" and Path(f"/proc/{pid}").exists() for pid, (name, _) in cpu.items())


def run_mission(out: Path, live: int | None) -> dict[str, float]:
    command = [IAUV, "mission", "--speed", "0.25", "--sensors", "ideal", "--out", str(out), "--quiet"]
    if live is not None:
        command += ["--live", str(live)]
    started = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cpu: dict[int, tuple[str, float]] = {}
    running: dict[int, tuple[str, float]] = {}  # the samples while the simulator ran
    while process.poll() is None:
        sample_processes(process.pid, cpu)
        if simulator_alive(cpu):
            running = dict(cpu)
        time.sleep(0.5)
    wall = time.monotonic() - started
    outcome = json.loads((out / "mission.json").read_text())
    ticks = max(1, outcome["timing"]["ticks"])
    per_process: dict[str, float] = defaultdict(float)
    for name, seconds in running.values():
        per_process[name] += seconds
    figures = {
        "sim time / wall time (whole run, start-up included)": outcome["sim_time"] / wall,
        # while stepping: the mission's first phase message to its last (the simulator's own figure on
        # diagnostics is its last second's, which moves by 2x from one second to the next on a busy host)
        "sim time / wall time (stepping, first tick to last)": outcome["timing"]["real_time_factor_over_run"],
        "CPU per tick, all processes [ms]": 1e3 * sum(per_process.values()) / ticks,
        "CPU after the run, the mission's metrics and figures [s]": sum(s for _, s in cpu.values())
        - sum(s for _, s in running.values()),
    }
    for name in ("stack", "simulator", "recorder", "live", "mission"):
        if name in per_process:
            figures[f"CPU per tick, {name} [ms]"] = 1e3 * per_process[name] / ticks
    figures["completed"] = float(outcome["phase"] == "COMPLETED")
    return figures


def run() -> dict[str, float]:
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as folder:
        base = Path(folder)
        for name, value in run_mission(base / "plain", None).items():
            figures[f"lockstep: {name}"] = value
        if shutil.which("node") and shutil.which("npm"):
            client = base / "client"
            shutil.copytree(CLIENT, client)
            subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=client, check=True, capture_output=True)
            port = 8765 + os.getpid() % 1000
            topics = ["/iauv/joint_states", "/tf", "/iauv/camera/image_raw", "/iauv/ground_truth/odom"]
            viewer = subprocess.Popen(
                ["node", "client.mjs", f"ws://127.0.0.1:{port}", "900", *topics],
                cwd=client,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            try:
                for name, value in run_mission(base / "live", port).items():
                    figures[f"lockstep --live, a client connected: {name}"] = value
            finally:
                viewer.kill()
                viewer.wait()
    return figures
