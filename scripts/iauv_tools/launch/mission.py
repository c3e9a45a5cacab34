"""`scripts/iauv mission`: the dynamic grasp of the paper, end to end.

Checks the whole configuration, then starts the recorder, the stack (its nodes and the sequencer, in
one process by default) and, unless --external-sim, the simulator, all in a ROS domain of their own
when the user set none. The start-up handshake (docs/interfaces.md, "Start-up") decides the first
tick: the simulator waits until the sequencer says every participant, the recorder and this process's
monitor (iauv_tools.launch.monitor) included, is ready.
It follows the task through its phases with a line at each transition and a progress line, aborts
safely when a process dies, and shuts everything down; the bag, mission.json, metrics.json and the
figures go into the output directory.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import sys
import threading
import time
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any

import rclpy
from iauv_common.atomic_files import write_json_atomically
from iauv_common.contract import ENDED_PHASES, NAMESPACE, Phase
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.spinning import interrupt
from iauv_common.validation import ConfigurationError
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions

from iauv_tools import environment
from iauv_tools.bags.recorder import DISK_FULL
from iauv_tools.cli import build_parser
from iauv_tools.domains import acquire_domain_id
from iauv_tools.launch.console import Console
from iauv_tools.launch.launcher import NodeProcess, container_process, first_unexpected_exit, node_process, stop_all
from iauv_tools.launch.mission_config import (
    SIMULATOR_FILES,
    STACK_FILES,
    MissionConfig,
    load_mission_config,
    parameter_file,
)
from iauv_tools.launch.monitor import MONITOR, MissionMonitor
from iauv_tools.live.port import port_problem
from iauv_tools.scheduling import run_as_batch

RECORDER = "/iauv_tools/recorder"
# Room kept for mission.json, metrics.json and the figures (under 1 MB in a mission) should the bag fill the disk.
RESULTS_RESERVE_BYTES = 8 * 1024 * 1024
DISK_FULL_FAILURE = "no room left for the bag (a full disk, a quota or a file size limit); it keeps what was flushed"
# At the end [s]: how long the simulator's last diagnostics (published once it stopped stepping) are
# waited for, before the stack is stopped and again after.
FINAL_DIAGNOSTICS_WAIT = 1.0
# The stack's nodes: (package, executable, class); the sequencer last.
STACK = [
    ("iauv_perception", "navigation", "iauv_perception.navigation_node:Navigation"),
    ("iauv_perception", "pose_estimation", "iauv_perception.pose_estimation_node:PoseEstimation"),
    ("iauv_perception", "grasp_planner", "iauv_perception.grasp_planner_node:GraspPlanner"),
    ("iauv_control", "vehicle_controller", "iauv_control.vehicle_controller_node:VehicleControllerNode"),
    ("iauv_control", "arm_controller", "iauv_control.arm_controller_node:ArmControllerNode"),
    ("iauv_control", "gripper_controller", "iauv_control.gripper_controller_node:GripperControllerNode"),
    ("iauv_mission", "sequencer", "iauv_mission.sequencer_node:Sequencer"),
]


class MissionError(Exception):
    """Bad input, found before anything starts."""


def output_directory(path: str | None) -> Path:
    out = Path(path) if path else environment.REPO / "results" / f"mission-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise MissionError(f"--out {out}: cannot write there ({error.strerror})") from error
    if (out / "bag").exists():
        raise MissionError(f"--out {out}: holds a mission already (bag/); choose another directory")
    return out


def check_free_space(out: Path, config: MissionConfig) -> None:
    needed = config.mission.bag_rate * config.mission.expected_duration * 1e6 + RESULTS_RESERVE_BYTES
    free = shutil.disk_usage(out).free
    if free < needed:
        raise MissionError(
            f"--out {out}: {free / 1e6:.0f} MB free, a mission needs about {needed / 1e6:.0f} MB (mission.bag_rate "
            f"{config.mission.bag_rate} MB/s x expected_duration {config.mission.expected_duration} s)"
        )


def reserve_room(out: Path) -> Path:
    """Set aside RESULTS_RESERVE_BYTES of the output's file system, so that the results can still be
    written when the bag fills the disk; released (unlinked) before they are written."""
    reserve = out / ".results-reserve"
    descriptor = os.open(reserve, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    try:
        os.posix_fallocate(descriptor, 0, RESULTS_RESERVE_BYTES)
    finally:
        os.close(descriptor)
    return reserve


def timing_of(values: dict[str, str]) -> dict[str, Any]:
    """The simulator's diagnostics as numbers (docs/interfaces.md, "Diagnostics")."""

    def number(key: str) -> float:
        try:
            return float(values[key])
        except (KeyError, ValueError):
            return float("nan")

    figures: dict[str, Any] = {
        key: int(number(key)) if values.get(key, "").isdigit() else number(key)
        for key in ("ticks", "unanswered_ticks", "ticks_answered_in_time", "ticks_answered_within_a_period")
    }
    for name in ("command_latency", "command_age", "tick_jitter"):
        figures[f"{name}_ms"] = {p: number(f"{name}_{p}_ms") for p in ("p50", "p99", "max")}
    figures["refused"] = {k.removeprefix("refused "): int(v) for k, v in values.items() if k.startswith("refused ")}
    figures["rejected"] = {k.removeprefix("rejected "): int(v) for k, v in values.items() if k.startswith("rejected ")}
    figures["publishers"] = {
        k.removeprefix("publishers "): int(v) for k, v in values.items() if k.startswith("publishers ")
    }
    figures["safe_state"] = [s for s in values.get("safe_state", "").split(", ") if s]
    figures["real_time_factor"] = number("real_time_factor")
    return figures


def stack_processes(config: MissionConfig, arguments: Any, files: dict[str, Path], logs: Path) -> list[NodeProcess]:
    parameter_files = [files[name] for name in STACK_FILES]
    if (arguments.processes or config.mission.processes) == "composed":
        return [container_process("stack", [spec for *_, spec in STACK], parameter_files, logs)]
    return [node_process(package, executable, executable, parameter_files, logs) for package, executable, _ in STACK]


def wait_until(condition: Callable[[], bool], processes: list[NodeProcess], timeout: float) -> None:
    """Until `condition` holds, for at most `timeout` [s] (and no longer than every one of `processes`
    runs as expected)."""
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline and not first_unexpected_exit(processes):
        time.sleep(0.01)


def transition_line(step: dict[str, Any]) -> str:
    """The console's line for one of the monitor's transitions (iauv_tools.launch.monitor, `history`)."""
    return f"phase {step['phase']} at {step['time']:.2f} s: {step['reason']}"


def follow(
    monitor: MissionMonitor,
    processes: list[NodeProcess],
    config: MissionConfig,
    say: Callable[[str], None],
    started: float,
) -> str | None:
    """Until the mission ends (and post_completion_time after), a process dies, or a timeout; returns
    the failure, if there was one. Says each transition as the monitor learns of it (within 0.1 s of wall
    time, however fast the mission runs) and a progress line every progress_period."""
    m = config.mission
    last_print, last_sim = time.monotonic(), 0.0
    failure: str | None = None
    failed_at: float | None = None
    shown = 0
    while True:
        time.sleep(0.05)
        now = time.monotonic()
        with monitor.lock:
            transitions = monitor.history[shown:]
        for step in transitions:
            say(transition_line(step))
        shown += len(transitions)
        died = first_unexpected_exit(processes)
        if died and failure is None:
            failure, failed_at = died, now
            say(died)
            monitor.abort(died)
        if failure is not None and now - failed_at > m.failure_grace:
            return failure
        phase = monitor.phase
        if phase is not None and phase.phase in ENDED_PHASES:
            start = phase.phase_start.sec + phase.phase_start.nanosec * 1e-9
            if monitor.sim_time >= start + m.post_completion_time:
                return failure
        if phase is None and now - started > m.startup_timeout:
            ready = monitor.stack_ready
            failure = f"no tick after {m.startup_timeout:.0f} s" + (
                f": the stack waits for {ready.detail}" if ready is not None and not ready.ready else ""
            )
            say(failure)
            return failure
        if now - started > m.wall_timeout:
            failure = f"the mission took longer than {m.wall_timeout:.0f} s of wall time"
            monitor.abort(failure)
            say(failure)
            time.sleep(1.0)
            return failure
        if now - last_print >= m.progress_period:
            rtf = (monitor.sim_time - last_sim) / (now - last_print)
            name = Phase(phase.phase).name if phase is not None else "STARTING"
            say(f"sim {monitor.sim_time:6.1f} s  {name:<11}  RTF {rtf:4.2f}")
            last_print, last_sim = now, monitor.sim_time


def run(arguments: Any, console: Console) -> int:
    if not 0.0 < arguments.speed <= 0.5:
        raise MissionError(f"--speed {arguments.speed}: must be in (0, 0.5] m/s (the paper flies 0.1, 0.2 and 0.25)")
    config = load_mission_config(
        arguments.config, arguments.sensors, arguments.speed, arguments.seed, arguments.stepping, arguments.external_sim
    )
    out = output_directory(arguments.out)
    check_free_space(out, config)
    if arguments.live is not None and (problem := port_problem("127.0.0.1", arguments.live)):
        raise MissionError(f"--live: {problem}")
    lease = None
    if "ROS_DOMAIN_ID" not in os.environ:
        lease = acquire_domain_id()
        os.environ["ROS_DOMAIN_ID"] = str(lease.domain_id)
    say = console.say
    config.parameters["sequencer"]["participants"] = [
        *config.parameters["sequencer"]["participants"],
        RECORDER,
        MONITOR,
    ]
    files = {}
    for name, tree in config.parameters.items():
        if arguments.external_sim and name not in STACK_FILES:
            continue  # the external simulator has its own configuration
        files[name] = out / "params" / f"{name}.yaml"
        files[name].parent.mkdir(parents=True, exist_ok=True)
        files[name].write_text(parameter_file(tree))
    env = environment.runtime_env()
    logs = out / "logs"
    recorder = NodeProcess(
        "recorder",
        [
            sys.executable,
            "-m",
            "iauv_tools.bags.recorder",
            "--all",
            "-o",
            str(out / "bag"),
            "--use-sim-time",
            "--ready-namespace",
            NAMESPACE,
        ],
        logs / "recorder.log",
        exit_meanings={DISK_FULL: DISK_FULL_FAILURE},
    )
    processes = [recorder, *stack_processes(config, arguments, files, logs)]
    if arguments.live is not None:
        live = [sys.executable, "-m", "iauv_tools.live", str(arguments.live), "--use-sim-time"]
        processes.append(NodeProcess("live", live, logs / "live.log"))
    simulator = None
    if not arguments.external_sim:
        simulator_files = [files[n] for n in SIMULATOR_FILES]
        simulator = node_process("iauv_sim", "simulator", "simulator", simulator_files, logs, sim_time=False)
        processes.append(simulator)
    say(f"output in {out} (ROS_DOMAIN_ID {os.environ['ROS_DOMAIN_ID']})")
    # No rclpy signal handlers: SIGINT and SIGTERM become KeyboardInterrupt here (main).
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)  # the monitor's sim time is the phases' stamps
    monitor = MissionMonitor()
    executor = LeanExecutor()
    executor.add_node(monitor)

    def spin() -> None:
        with contextlib.suppress(ExternalShutdownException):
            executor.spin()

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    outcome: dict[str, Any] = {
        "speed": arguments.speed,
        "seed": arguments.seed,
        "sensors": arguments.sensors,
        "stepping": config.parameters["simulator"]["stepping"] if not arguments.external_sim else arguments.stepping,
        "external_sim": bool(arguments.external_sim),
        "processes": arguments.processes or config.mission.processes,
        "configuration": config.sources,
        "post_completion_time": config.mission.post_completion_time,  # the report's analysis ends there
        "domain_id": int(os.environ["ROS_DOMAIN_ID"]),
    }
    started = time.monotonic()
    failure = None
    reserve = reserve_room(out)
    try:
        for process in processes:
            process.start(env)
        if problem := run_as_batch():  # the monitor's threads; only after the processes started (they inherit it)
            say(f"the orchestrator is {problem}")
        say(
            "started the recorder, the stack"
            + ("; driving an external simulator" if arguments.external_sim else " and the simulator")
        )
        failure = follow(monitor, processes, config, say, started)
        if arguments.external_sim:  # not stopped by us, it publishes no diagnostics at its end: its next ones
            count = monitor.diagnostics_count
            wait_until(lambda: monitor.diagnostics_count > count, processes, 1.5)
    except KeyboardInterrupt:
        say("interrupted: shutting down")
        outcome["interrupted"] = True
    finally:
        # Ignored from here on, interrupted or not (see iauv_common.ros.spinning.interrupt).
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        if simulator is not None:  # it stops stepping first; the stack goes while it flushes its last messages
            simulator.interrupt()
            wait_until(
                lambda: monitor.final_diagnostics or simulator.exit_code() is not None, [], FINAL_DIAGNOSTICS_WAIT
            )
        stop_all([p for p in processes if p is not recorder])
        if simulator is not None:  # our simulator's last diagnostics, as it stopped: of every tick
            wait_until(lambda: monitor.final_diagnostics, [], FINAL_DIAGNOSTICS_WAIT)
        stop_all([recorder])
        reserve.unlink(missing_ok=True)
        executor.shutdown()
        spinner.join(timeout=5.0)
        phase = monitor.phase
        monitor.destroy_node()
        rclpy.try_shutdown()
        if lease is not None:
            lease.release()
    final = Phase(phase.phase).name if phase is not None else "IDLE"
    reason = phase.reason if phase is not None else (failure or "the mission never started")
    if final not in ("COMPLETED", "ABORTED"):
        final, reason = "ABORTED", failure or ("interrupted" if outcome.get("interrupted") else reason)
    outcome |= {
        "phase": final,
        "reason": reason,
        "failure": failure,
        "transitions": monitor.history,
        "restarts": monitor.restarts,
        "sim_time": monitor.sim_time,
        "wall_time": time.monotonic() - started,
        "timing": timing_of(monitor.diagnostics) | {"real_time_factor_over_run": monitor.real_time_factor_over_run()},
    }
    try:
        write_json_atomically(out / "mission.json", outcome)
    except OSError as error:
        say(f"could not write {out / 'mission.json'}: {error.strerror}")
        return 1
    say(f"ended in {final} after {outcome['sim_time']:.1f} s of sim time ({outcome['wall_time']:.0f} s wall): {reason}")
    for step in outcome["transitions"]:
        say(f"  {step['time']:7.2f} s  {step['phase']:<11} {step['reason']}")
    if not arguments.no_report and (out / "bag" / "metadata.yaml").is_file():
        try:
            from iauv_mission.report import write_report

            metrics = write_report(out)
        except (ValueError, OSError) as error:
            say(f"no report: {error}")
        else:
            say(f"metrics in {out / 'metrics.json'}, figures in {out / 'figures'}")
            for line in metrics.get("summary", []):
                say(f"  {line}")
    if outcome.get("interrupted"):
        return 130
    return 0 if final == "COMPLETED" else 1


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["mission", *argv])
    console = Console(quiet=arguments.quiet)
    # A terminated mission still stops its processes; and Ctrl-C works even when the mission was started
    # with SIGINT ignored (as a background job of a non-interactive shell is), which Python would keep.
    # The first Ctrl-C or SIGTERM stops the mission; one more (a campaign stopping its worker may send
    # both) must not cut the stop short, even before the `finally` that stops the nodes is reached: they
    # run in sessions of their own and would outlive the mission (`interrupt` ignores both after it).
    signal.signal(signal.SIGTERM, interrupt)
    signal.signal(signal.SIGINT, interrupt)
    # A terminal that closes (SIGHUP) only silences the console (iauv_tools.launch.console): the
    # mission runs to its end and writes its results.
    signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        return run(arguments, console)
    except ConfigurationError as error:
        for problem in error.problems:
            console.error(f"scripts/iauv mission: error: {problem}")
        return 2
    except MissionError as error:
        console.error(f"scripts/iauv mission: error: {error}")
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
