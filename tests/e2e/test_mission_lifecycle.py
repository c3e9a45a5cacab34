"""The mission's life cycle with real processes: Ctrl-C, a node that dies, an external simulator, and
`scripts/iauv report` redrawing a mission from its bag."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from iauv_tools.launch.mission import STACK
from iauv_tools.launch.mission_config import load_mission_config, parameter_file
from tests.support.missions import IAUV, MissionRunner

pytestmark = [pytest.mark.process, pytest.mark.e2e]
# The stack's nodes that answer ticks (iauv_common.ros.ticked_node); the other two answer images and plans.
TICKED = ("navigation", "vehicle_controller", "arm_controller", "gripper_controller", "sequencer")


def processes_naming(text: str, *more: str) -> list[int]:
    """PIDs of live processes whose command line contains `text` (and each of `more`)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = next(line for line in (entry / "status").read_text().splitlines() if line.startswith("State:"))
        except (OSError, StopIteration):
            continue
        if all(t in cmdline for t in (text, *more)) and "zombie" not in state:
            found.append(int(entry.name))
    return found


def thread_policies(pid: int) -> set[int]:
    """The scheduling policies of the process's threads (os.SCHED_*)."""
    policies = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        with contextlib.suppress(ProcessLookupError):  # a thread that ended since the listing
            policies.add(os.sched_getscheduler(int(task.name)))
    return policies


def wait_for(condition: object, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.2)
    return False


def kill_leftovers(out: Path) -> None:
    """After a failed test, nothing of its mission may live on into the next test."""
    for pid in processes_naming(str(out)):
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)


def read_until_transition_to(phase: str, mission: subprocess.Popen, seen: list[str]) -> bool:
    """Read the mission's console (into `seen`) until the line of a transition to `phase`
    (iauv_tools.launch.mission.transition_line, said as the transition comes, however fast the host);
    False if it ends first. The progress line (every 2 s of wall time) may never fall in a short phase,
    and the summary at the end names every phase too: neither counts."""
    for line in mission.stderr:
        seen.append(line)
        if line.startswith(f"[mission] phase {phase} at "):
            return True
    return False


def start_mission(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [IAUV, "mission", "--out", str(out), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_ctrl_c_stops_every_process_and_leaves_a_readable_bag(tmp_path: Path) -> None:
    """Also: the recorder and the orchestrator run at SCHED_BATCH, the simulator and the stack at the
    normal policy, every thread of each (iauv_tools.scheduling)."""
    out = tmp_path / "out"
    mission = start_mission(out)
    seen: list[str] = []
    try:
        assert read_until_transition_to("TRACKING", mission, seen), "".join(seen)[-3000:]  # mid-mission
        (recorder,) = processes_naming("iauv_tools.bags.recorder", str(out))
        (simulator,) = processes_naming("iauv_sim/simulator", str(out))
        (stack,) = processes_naming("iauv_common/container", str(out))
        policies = {pid: thread_policies(pid) for pid in (mission.pid, recorder, simulator, stack)}
        mission.send_signal(signal.SIGINT)
        _, errors = mission.communicate(timeout=120)
        left = [] if wait_for(lambda: not processes_naming(str(out)), 30) else processes_naming(str(out))
    finally:
        kill_leftovers(out)
    assert "interrupted: shutting down" in errors
    assert mission.returncode != 0
    assert policies[mission.pid] == policies[recorder] == {os.SCHED_BATCH}, policies
    assert policies[simulator] == policies[stack] == {os.SCHED_OTHER}, policies
    assert not left, f"left behind: {left}"
    info = subprocess.run([IAUV, "bag", "info", str(out / "bag")], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0 and "from the file footer" in info.stdout, info.stdout + info.stderr


def test_a_node_that_dies_ends_the_mission_in_a_safe_abort_with_the_reason(tmp_path: Path) -> None:
    out = tmp_path / "out"
    mission = start_mission(out, "--processes", "separate")
    navigation = ("iauv_perception/navigation ", str(out))
    seen: list[str] = []
    try:
        assert read_until_transition_to("TRACKING", mission, seen), "".join(seen)[-3000:]  # mid-mission
        pids = processes_naming(*navigation)
        assert pids, "no navigation process"
        for pid in pids:
            os.kill(pid, signal.SIGKILL)
        _, errors = mission.communicate(timeout=120)
        left = [] if wait_for(lambda: not processes_naming(str(out)), 30) else processes_naming(str(out))
    finally:
        kill_leftovers(out)
    assert mission.returncode == 1, errors[-2000:]
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["phase"] == "ABORTED" and "navigation exited" in outcome["reason"], outcome
    assert not left, f"left behind: {left}"


def start_external_simulator(tmp_path: Path, contract_v1: bool = False) -> subprocess.Popen:
    """Our simulator started by hand, as a third party's would be, with the parameters a mission with ideal
    sensors at 0.2 m/s gives it; its output goes to tmp_path/simulator.log. With `contract_v1`, as a
    contract-v1 simulator (tests.support.v1_simulator) with v1's start: a publisher on every command topic,
    then the settle time a mission needs (docs/interfaces.md, "Start-up")."""
    parameters = tmp_path / "simulator.yaml"
    if not parameters.exists():
        config = load_mission_config(None, "ideal", 0.2, 1, None)
        values = config.parameters["simulator"] | config.parameters["object"]
        if contract_v1:
            values |= {"startup": "peers", "startup_settle": 1.5}
        parameters.write_text(parameter_file(values))
    program = (
        [sys.executable, "-m", "tests.support.v1_simulator"] if contract_v1 else [IAUV, "run", "iauv_sim", "simulator"]
    )
    with (tmp_path / "simulator.log").open("a") as log:
        return subprocess.Popen(
            [*program, "--ros-args", "-r", "__ns:=/iauv", "--params-file", str(parameters)],
            stdout=log,
            stderr=subprocess.STDOUT,
        )


def stop(simulator: subprocess.Popen) -> None:
    simulator.send_signal(signal.SIGINT)
    try:
        simulator.wait(60)
    except subprocess.TimeoutExpired:
        simulator.kill()
        simulator.wait(10)


def external_mission(tmp_path: Path, out: Path, contract_v1: bool = False) -> subprocess.CompletedProcess:
    """`scripts/iauv mission --external-sim` (ideal sensors) against start_external_simulator's simulator."""
    simulator = start_external_simulator(tmp_path, contract_v1)
    try:
        return subprocess.run(
            [IAUV, "mission", "--external-sim", "--sensors", "ideal", "--out", str(out), "--quiet"],
            capture_output=True,
            text=True,
            timeout=900,
        )
    finally:
        stop(simulator)
        kill_leftovers(out)


def test_the_stack_drives_an_external_simulator(tmp_path: Path) -> None:
    """The mission told its simulator is external: the start-up handshake decides the first tick."""
    out = tmp_path / "out"
    result = external_mission(tmp_path, out)
    metrics = json.loads((out / "metrics.json").read_text())
    assert result.returncode == 0, result.stderr[-3000:]
    assert metrics["final_phase"] == "COMPLETED" and metrics["grasp"]["held_at_end"]
    assert not (out / "params" / "simulator.yaml").exists(), "our simulator was configured, not the external one"


def test_a_simulator_of_contract_v1_is_taken_for_one_and_the_mission_completes(tmp_path: Path) -> None:
    """Issue 14: a simulator that publishes no simulator/info and knows no handshake nor stamped thrust is
    version 1; every node says so once and the stack works with it (unstamped thrust). Before, the
    recorder waited for simulator/info for ever, the stack never became ready and the mission stayed IDLE."""
    out = tmp_path / "out"
    result = external_mission(tmp_path, out, contract_v1=True)
    assert result.returncode == 0, result.stderr[-3000:]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["final_phase"] == "COMPLETED" and metrics["grasp"]["held_at_end"]
    log = (out / "logs" / "stack.log").read_text()
    for node in TICKED:
        said = [line for line in log.splitlines() if f"[iauv.{node}]: a tick without simulator/info" in line]
        assert len(said) == 1 and "a contract v1 simulator" in said[0], node
    assert metrics["counts"]["thrusters/command"] > 0 and "thrusters/command_stamped" not in metrics["counts"]


def test_an_external_simulator_that_restarts_mid_run_is_followed_and_the_mission_starts_over(tmp_path: Path) -> None:
    """Issue 14's acceptance: the simulator is stopped once the mission is TRACKING and a new one starts at
    t = 0. The stack's processes live on (the orchestrator would abort on any exit), every ticked node
    logs the restart and resets, the sequencer starts the mission over from NAVIGATION
    (docs/interfaces.md, "Restarts"), and the mission completes in the new session."""
    out = tmp_path / "out"
    simulator = start_external_simulator(tmp_path)
    mission = start_mission(out, "--external-sim", "--sensors", "ideal")  # the stack composed in one process
    seen: list[str] = []
    try:
        assert read_until_transition_to("TRACKING", mission, seen), "".join(seen)[-3000:]
        assert mission.poll() is None, "".join(seen)[-3000:]
        stack = processes_naming("iauv_common/container", str(out))
        stop(simulator)
        simulator = start_external_simulator(tmp_path)
        assert read_until_transition_to("RESTART", mission, seen), "".join(seen)[-3000:]
        # well into the new session
        assert read_until_transition_to("POSITIONING", mission, seen), "".join(seen)[-3000:]
        after = processes_naming("iauv_common/container", str(out))
        _, rest = mission.communicate(timeout=900)
    finally:
        stop(simulator)
        kill_leftovers(out)
    errors = "".join(seen) + rest
    outcome = json.loads((out / "mission.json").read_text())
    phases = [t["phase"] for t in outcome["transitions"]]
    assert mission.returncode == 0 and outcome["phase"] == "COMPLETED", errors[-3000:]
    assert outcome["restarts"] == 1 and phases.index("RESTART") > phases.index("TRACKING"), phases
    assert phases[phases.index("RESTART") + 1] == "NAVIGATION", phases
    assert stack and after == stack, f"the stack's process was {stack} before the restart, {after} after"
    log = (out / "logs" / "stack.log").read_text()
    for _, node, _ in STACK:
        said = [line for line in log.splitlines() if f"[iauv.{node}]: the simulator started a new session" in line]
        assert len(said) == 1 and "restart 1, the old session's inputs and the state reset" in said[0], node
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["final_phase"] == "COMPLETED" and metrics["grasp"]["held_at_end"]


def test_report_redraws_the_metrics_and_figures_from_the_bag(missions: MissionRunner, tmp_path: Path) -> None:
    run = missions("ideal", 0.25)
    copy = tmp_path / "again"
    copy.mkdir()
    (copy / "bag").symlink_to(run["out"] / "bag")
    (copy / "mission.json").write_text((run["out"] / "mission.json").read_text())  # the cruise speed
    result = subprocess.run([IAUV, "report", str(copy)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    redrawn = json.loads((copy / "metrics.json").read_text())
    original = run["metrics"]
    for key in ("final_phase", "grasp", "vehicle", "arm", "perception", "phases"):
        assert redrawn[key] == original[key], key
    for figure in redrawn["figures"]:
        assert (copy / figure).stat().st_size > 10_000


def test_a_closed_console_does_not_stop_the_mission(tmp_path: Path) -> None:
    """Issue 17: the terminal hangs up (SIGHUP) and the pipe of its output closes; the mission runs to its
    end (cut short here: TRACKING may last 1.5 s) and writes its results."""
    config = tmp_path / "short.yaml"
    config.write_text(
        "mission: {post_completion_time: 0.5}\nparameters:\n  sequencer: {phases: {timeouts: "
        "{NAVIGATION: 60.0, TRACKING: 1.5, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}}}\n"
    )
    out = tmp_path / "out"
    mission = start_mission(out, "--config", str(config), "--no-report")
    try:
        assert wait_for(lambda: (out / "logs" / "simulator.log").exists(), 120)
        mission.stdout.close()
        mission.stderr.close()  # the console is gone: every later line goes nowhere
        mission.send_signal(signal.SIGHUP)
        assert mission.wait(600) == 1  # ABORTED: the tracking timeout of the cut-short mission
    finally:
        kill_leftovers(out)
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["phase"] == "ABORTED" and "tracking timed out" in outcome["reason"], outcome
