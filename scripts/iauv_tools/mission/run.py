"""`scripts/iauv mission`: the dynamic grasp of the paper, end to end.

Starts the recorder, the perception and control nodes and the sequencer, waits until they are up, then
the simulator (unless --external-sim), follows the task through its phases with a progress line, and
shuts everything down; the bag, metrics.json and the figures go into the output directory.
"""

from __future__ import annotations

import contextlib
import copy
import json
import signal
import sys
import threading
import time
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np
import rclpy
import yaml
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from iauv_control.ros_support import load_defaults
from iauv_tools import environment
from iauv_tools.cli import build_parser
from iauv_tools.mission.launcher import NodeProcess, first_unexpected_exit, node_process, stop_all, write_parameters
from iauv_tools.mission.phases import ABORTED, COMPLETED, PHASES, PhaseSettings
from iauv_tools.mission.sequencer import Sequencer

DEFAULT_CONFIG = environment.REPO / "config" / "mission.yaml"
STACK = [
    ("iauv_perception", "navigation", "navigation"),
    ("iauv_perception", "pose_estimation", "pose_estimation"),
    ("iauv_perception", "grasp_planner", "grasp_planner"),
    ("iauv_control", "vehicle_controller", "vehicle_controller"),
    ("iauv_control", "arm_controller", "arm_controller"),
    ("iauv_control", "gripper_controller", "gripper_controller"),
]
TOP_LEVEL = {"mission", "ideal_sensors", "nodes"}


class MissionError(Exception):
    """Bad input, found before anything starts."""


def merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    merged = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def load_config(path: str | None) -> dict[str, Any]:
    config = yaml.safe_load(DEFAULT_CONFIG.read_text())
    if path is None:
        return config
    file = Path(path)
    if not file.is_file():
        raise MissionError(f"--config {path}: no such file")
    try:
        override = yaml.safe_load(file.read_text())
    except yaml.YAMLError as error:
        raise MissionError(f"--config {path}: not valid YAML ({error})") from error
    if override is None:
        return config
    if not isinstance(override, dict):
        raise MissionError(f"--config {path}: expected a mapping with some of {sorted(TOP_LEVEL)}")
    unknown = set(override) - TOP_LEVEL
    if unknown:
        raise MissionError(f"--config {path}: unknown sections {sorted(unknown)}; known: {sorted(TOP_LEVEL)}")
    return merge(config, override)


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


def phase_settings(config: dict[str, Any]) -> PhaseSettings:
    try:
        return PhaseSettings(**config["mission"]["phases"])
    except TypeError as error:
        raise MissionError(f"mission.phases: {error}") from error


def node_parameters(config: dict[str, Any], speed: float, seed: int, sensors: str) -> dict[str, dict[str, Any]]:
    nodes = copy.deepcopy(config.get("nodes") or {})
    parameters: dict[str, dict[str, Any]] = {name: nodes.get(name, {}) for _, _, name in STACK}
    parameters["simulator"] = merge(nodes.get("simulator", {}), {"seed": seed})
    parameters["vehicle_controller"] = merge(parameters["vehicle_controller"], {"reference": {"cruise_speed": speed}})
    if sensors == "ideal":
        ideal = config.get("ideal_sensors") or {}
        for name, override in ideal.items():
            parameters[name] = merge(parameters.get(name, {}), override)
    return parameters


def run(arguments: Any) -> int:
    if not 0.0 < arguments.speed <= 0.5:
        raise MissionError(f"--speed {arguments.speed}: must be in (0, 0.5] m/s (the paper flies 0.1, 0.2 and 0.25)")
    config = load_config(arguments.config)
    settings = phase_settings(config)
    out = output_directory(arguments.out)
    mission = config["mission"]
    control = load_defaults("iauv_control", "control")
    parameters = node_parameters(config, arguments.speed, arguments.seed, arguments.sensors)
    env = environment.runtime_env()
    logs = out / "logs"
    recorder = NodeProcess(
        "recorder",
        [sys.executable, "-m", "iauv_tools.recorder", "--all", "-o", str(out / "bag"), "--use-sim-time"],
        logs / "recorder.log",
    )
    stack = [
        node_process(
            package, executable, name, write_parameters(out / "params" / f"{name}.yaml", name, parameters[name]), logs
        )
        for package, executable, name in STACK
    ]
    simulator = (
        None
        if arguments.external_sim
        else node_process(
            "iauv_sim",
            "simulator",
            "simulator",
            write_parameters(out / "params" / "simulator.yaml", "simulator", parameters["simulator"]),
            logs,
        )
    )
    say = (
        (lambda _: None) if arguments.quiet else (lambda text: print(f"[mission] {text}", file=sys.stderr, flush=True))
    )
    say(f"output in {out}")
    # No rclpy signal handlers: SIGINT and SIGTERM become KeyboardInterrupt here (main), and rclpy's
    # handler thread, left running at exit, aborted the process ("terminate called without an active
    # exception").
    rclpy.init(args=["--ros-args", "-p", "use_sim_time:=true"], signal_handler_options=SignalHandlerOptions.NO)
    sequencer = Sequencer(
        settings,
        float(control["gripper"]["fingertip_radius"]),
        float(control["arm"]["safety_height"]),
        float(control["gripper"]["force_setpoint"]),
        np.asarray(control["arm"]["carry_position"], float),
        str(control["odometry_topic"]),
    )
    executor = SingleThreadedExecutor()
    executor.add_node(sequencer)

    def spin() -> None:
        with contextlib.suppress(ExternalShutdownException):
            executor.spin()

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    processes: list[NodeProcess] = [recorder, *stack]
    outcome: dict[str, Any] = {
        "speed": arguments.speed,
        "seed": arguments.seed,
        "sensors": arguments.sensors,
        "external_sim": bool(arguments.external_sim),
    }
    started = time.monotonic()
    try:
        for process in processes:
            process.start(env)
        wait_for_nodes(sequencer, [name for _, _, name in STACK], float(mission["startup_timeout"]), processes)
        if simulator is not None:
            simulator.start(env)
            processes.append(simulator)
        say("the stack is up" + ("; driving the external simulator" if simulator is None else "; simulator started"))
        sequencer.start_requested = True
        follow(sequencer, processes, mission, say, started)
    except KeyboardInterrupt:
        say("interrupted: shutting down")
        outcome["interrupted"] = True
    finally:
        stop_all([p for p in processes if p is not recorder])
        stop_all([recorder])
        executor.shutdown()
        spinner.join(timeout=5.0)
        sequencer.destroy_node()
        rclpy.try_shutdown()
    machine = sequencer.machine
    outcome |= {
        "phase": PHASES[machine.phase],
        "reason": machine.reason,
        "transitions": [{"time": t, "phase": PHASES[p], "reason": r} for t, p, r in machine.history],
        "sim_time": sequencer.sim_time,
        "wall_time": time.monotonic() - started,
    }
    (out / "mission.json").write_text(json.dumps(outcome, indent=2))
    say(
        f"ended in {outcome['phase']} after {sequencer.sim_time:.1f} s of sim time "
        f"({outcome['wall_time']:.0f} s wall): "
        f"{machine.reason}"
    )
    for step in outcome["transitions"]:
        say(f"  {step['time']:7.2f} s  {step['phase']:<11} {step['reason']}")
    if not arguments.no_report:
        from iauv_tools.report import write_report

        metrics = write_report(out)
        say(f"metrics in {out / 'metrics.json'}, figures in {out / 'figures'}")
        for line in metrics.get("summary", []):
            say(f"  {line}")
    return 0 if machine.phase == COMPLETED else 1


def wait_for_nodes(sequencer: Sequencer, names: list[str], timeout: float, processes: list[NodeProcess]) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        failure = first_unexpected_exit(processes)
        if failure:
            raise RuntimeError(failure)
        present = {name for name, namespace in sequencer.get_node_names_and_namespaces() if namespace == "/iauv"}
        if set(names) <= present:
            return
        time.sleep(0.2)
    raise RuntimeError(f"nodes not up after {timeout:.0f} s: {sorted(set(names) - present)}")


def follow(
    sequencer: Sequencer, processes: list[NodeProcess], mission: dict[str, Any], say: Any, started: float
) -> None:
    progress_period = float(mission["progress_period"])
    hold = float(mission["post_completion_time"])
    wall_timeout = float(mission["wall_timeout"])
    grace = float(mission["failure_grace"])
    last_print, last_sim = time.monotonic(), sequencer.sim_time
    failed_at = None
    while True:
        time.sleep(0.05)
        failure = first_unexpected_exit(processes)
        if failure and not sequencer.failure:
            sequencer.failure = failure
            say(failure)
        if failure:
            failed_at = failed_at or time.monotonic()
            if time.monotonic() - failed_at > grace:
                if sequencer.machine.phase not in (COMPLETED, ABORTED):
                    sequencer.machine.abort(sequencer.sim_time, failure)
                return
        machine = sequencer.machine
        if machine.phase in (COMPLETED, ABORTED) and sequencer.sim_time >= machine.phase_start + hold:
            return
        now = time.monotonic()
        if now - started > wall_timeout:
            sequencer.failure = f"the mission took longer than {wall_timeout:.0f} s of wall time"
            machine.abort(sequencer.sim_time, sequencer.failure)
            return
        if now - last_print >= progress_period:
            rtf = (sequencer.sim_time - last_sim) / (now - last_print)
            say(f"sim {sequencer.sim_time:6.1f} s  {PHASES[machine.phase]:<11}  RTF {rtf:4.2f}")
            last_print, last_sim = now, sequencer.sim_time


def interrupt(*_: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["mission", *argv])
    # A terminated mission still stops its processes; and Ctrl-C works even when the mission was started
    # with SIGINT ignored (as a background job of a non-interactive shell is), which Python would keep.
    signal.signal(signal.SIGTERM, interrupt)
    signal.signal(signal.SIGINT, interrupt)
    try:
        return run(arguments)
    except MissionError as error:
        print(f"scripts/iauv mission: error: {error}", file=sys.stderr)
        return 2
    except RuntimeError as error:
        print(f"scripts/iauv mission: {error}", file=sys.stderr)
        return 1
