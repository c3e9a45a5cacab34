"""A realtime mission (issue 13): the simulator runs free on the wall clock, at realtime_factor 0.25 (a
quarter of real time: a mission needs 24-31 ms of CPU per 10 ms tick on 2 cores, so the
factor leaves room on a CI machine running another job; beside two other missions at once, one run
aborted after 7 s with most ticks unanswered, which the test allows). It starts with the same handshake as a
lockstep mission (the simulator waited for stack/ready). The mission ends in one final phase with its
reason, and the timing figures (unanswered ticks, ticks answered within a period, command latency and
age, tick jitter) are in mission.json, in metrics.json and in the summary; every thrust command the
simulator took was finite. Nothing here asserts speed: how many ticks were answered in time is the
machine's business, the benchmark's figure (`scripts/iauv bench mission`)."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from iauv_common.message_definitions import stack_typestore
from rosbags.highlevel import AnyReader

from tests.e2e.test_mission_lifecycle import kill_leftovers, processes_naming, start_mission, wait_for
from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
FACTOR = 0.25  # realtime_factor
CONFIG = f"""
parameters:
  simulator: {{realtime_factor: {FACTOR}}}
"""


def test_a_realtime_mission_ends_in_a_final_phase_and_reports_its_timing(tmp_path: Path) -> None:
    config = tmp_path / "realtime.yaml"
    config.write_text(CONFIG)
    out = tmp_path / "mission"
    result = subprocess.run(
        [IAUV, "mission", "--stepping", "realtime", "--config", str(config), "--out", str(out), "--sensors", "noisy"],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["stepping"] == "realtime"
    assert outcome["phase"] in ("COMPLETED", "ABORTED") and outcome["reason"], outcome
    # the same start-up handshake as in lockstep: no side took the other for contract v1
    logs = {name: (out / "logs" / f"{name}.log").read_text() for name in ("simulator", "stack")}
    assert "a contract v1 stack" not in logs["simulator"]
    assert "a contract v1 simulator" not in logs["stack"]
    print(f"realtime {FACTOR}: {outcome['phase']} ({outcome['reason']}), timing {outcome['timing']}")
    timing = outcome["timing"]
    # at least the second every abort guard waits (on a machine running two other missions it aborted
    # after 701 ticks, 477 of them unanswered: how long it lasts is the machine's business)
    assert timing["ticks"] >= 100
    assert 0 <= timing["unanswered_ticks"] <= timing["ticks"]
    assert 0 <= timing["ticks_answered_in_time"] <= timing["ticks"]
    # answered before the step is within a period too (the last tick is not judged)
    assert timing["ticks_answered_in_time"] <= timing["ticks_answered_within_a_period"] + 1 <= timing["ticks"] + 1
    for name in ("command_latency_ms", "command_age_ms", "tick_jitter_ms"):
        assert all(math.isfinite(timing[name][p]) for p in ("p50", "p99", "max")), (name, timing[name])
    # sim time never runs ahead of the wall clock times realtime_factor (behind it on a loaded machine)
    assert 0 < timing["real_time_factor_over_run"] <= 1.1 * FACTOR, timing
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["timing"] == timing
    assert f"ticks {timing['ticks']}: {timing['unanswered_ticks']} unanswered" in result.stderr + result.stdout
    assert "over the run" in result.stderr + result.stdout
    store = stack_typestore()
    with AnyReader([out / "bag"], default_typestore=store) as reader:
        thrust = [c for c in reader.connections if c.topic == "/iauv/thrusters/command_stamped"]
        commands = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=thrust)]
    assert commands
    assert all(math.isfinite(v) for m in commands for v in m.thrust)


FAULTS = f"""
mission: {{wall_timeout: 150.0}}
parameters:
  simulator:
    realtime_factor: {FACTOR}
    sensors: {{camera: {{outage_start: 4.5, outage_duration: 2.0}}}}
"""
OUTAGE = (4.5e9, 6.5e9)  # [ns] of sim time


def test_a_camera_outage_and_a_stalled_controller_leave_the_stack_answering(tmp_path: Path) -> None:
    """Realtime, the nodes in processes of their own: the camera publishes nothing for 2 s of sim time
    (sensors.camera.outage_*, in TRACKING) and the gripper controller is stopped for 1 s of wall time
    (SIGSTOP, SIGCONT) later. The vehicle controller answers ticks all through the outage, the stall
    shows as unanswered ticks in the mission's timing, every thrust command is finite, and the mission
    ends in one final phase (the wall timeout cuts it short: what is checked here comes before)."""
    config = tmp_path / "faults.yaml"
    config.write_text(FAULTS)
    out = tmp_path / "mission"
    options = ("--stepping", "realtime", "--processes", "separate", "--sensors", "noisy", "--config", str(config))
    mission = start_mission(out, *options)
    gripper = ("iauv_control/gripper_controller ", str(out))
    try:
        log = out / "logs" / "simulator.log"
        assert wait_for(lambda: log.exists() and "first tick: stepping" in log.read_text(), 180)
        time.sleep(8.0 / 0.25)  # about 8 s of sim time: after the outage
        for pid in processes_naming(*gripper):
            os.kill(pid, signal.SIGSTOP)
        time.sleep(1.0)
        for pid in processes_naming(*gripper):
            os.kill(pid, signal.SIGCONT)
        mission.communicate(timeout=600)
    finally:
        kill_leftovers(out)
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["phase"] in ("COMPLETED", "ABORTED") and "exited" not in outcome["reason"], outcome
    assert outcome["sim_time"] > 9.0, outcome  # the stall came before the end
    assert outcome["timing"]["unanswered_ticks"] > 0, outcome["timing"]
    store = stack_typestore()
    with AnyReader([out / "bag"], default_typestore=store) as reader:
        wanted = {"/iauv/camera/image_raw": [], "/iauv/thrusters/command_stamped": []}
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, _, raw in reader.messages(connections=connections):
            message = reader.deserialize(raw, connection.msgtype)
            stamp = message.header.stamp.sec * 10**9 + message.header.stamp.nanosec
            wanted[connection.topic].append((stamp, getattr(message, "thrust", None)))
    images = [s for s, _ in wanted["/iauv/camera/image_raw"]]
    assert not [s for s in images if OUTAGE[0] <= s < OUTAGE[1]]
    assert any(s < OUTAGE[0] for s in images) and any(s >= OUTAGE[1] for s in images)
    thrust = wanted["/iauv/thrusters/command_stamped"]
    during = [s for s, _ in thrust if OUTAGE[0] <= s < OUTAGE[1]]
    assert len(during) > 20, len(during)  # of 200 ticks: how many is the machine's business
    assert all(math.isfinite(v) for _, values in thrust for v in values)
