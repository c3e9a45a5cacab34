"""Faults injected into one running mission (issue 17), its nodes in processes of their own: the pose
estimator stopped for 2 s (SIGSTOP, then SIGCONT), a foreign publisher of thrust commands for 3 s, then
the vehicle controller killed (SIGKILL). The mission ends in one final phase, the safe abort, with the
reason; the simulator counted the foreign commands and saw the second publisher, the silent thrusters
went to their safe state, and every result file is there and readable. A disk too small for the
mission's bag is refused before anything starts; a disk that fills while the mission runs (a small
tmpfs of its own in a mount namespace, or a file size limit where mounting is not allowed) ends it in a
clean abort with its results written."""

from __future__ import annotations

import json
import os
import resource
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
import rclpy
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.qos import RELIABLE
from rclpy.context import Context
from rclpy.node import Node

from iauv_msgs.msg import ThrusterCommand
from tests.e2e.test_mission_lifecycle import kill_leftovers, processes_naming, start_mission, wait_for
from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]


THRUSTERS = len(package_defaults("iauv_sim", "iauv")["robot"]["thrusters"]["positions"]) // 3


def foreign_thrust(seconds: float) -> int:
    """Publish valid thrust stamped an hour ahead (no tick has that stamp) on the mission's topic."""
    context = Context()
    rclpy.init(context=context)
    node = Node("intruder", context=context)
    publisher = node.create_publisher(ThrusterCommand, "/iauv/thrusters/command_stamped", RELIABLE)
    # Matched first to the mission's two readers of the topic, the simulator and the recorder: on a loaded
    # machine discovery alone took longer than the 3 s, and the simulator never heard the intruder.
    matched = wait_for(lambda: publisher.get_subscription_count() >= 2, 120)
    sent = 0
    deadline = time.monotonic() + seconds if matched else 0.0
    while time.monotonic() < deadline:
        message = ThrusterCommand(thrust=[50.0] * THRUSTERS)
        message.header.stamp.sec = 3600
        publisher.publish(message)
        sent += 1
        time.sleep(0.02)
    node.destroy_node()
    rclpy.try_shutdown(context=context)
    return sent


def test_stopped_node_foreign_publisher_and_killed_controller_end_in_a_safe_abort(tmp_path: Path) -> None:
    out = tmp_path / "out"
    # At 0.1 m/s the mission lasts some 30 s of sim time; the faults take about 10 s of wall time, which
    # a host stepping up to 3x faster than real time (1.7x was seen in CI) still fits into.
    mission = start_mission(out, "--quiet", "--processes", "separate", "--seed", "2", "--speed", "0.1")
    pose = ("iauv_perception/pose_estimation ", str(out))
    vehicle = ("iauv_control/vehicle_controller ", str(out))
    try:
        log = out / "logs" / "simulator.log"
        assert wait_for(lambda: log.exists() and "first tick: stepping" in log.read_text(), 180)
        time.sleep(4.0)  # navigating, or tracking on a fast host
        for pid in processes_naming(*pose):
            os.kill(pid, signal.SIGSTOP)
        time.sleep(2.0)
        for pid in processes_naming(*pose):
            os.kill(pid, signal.SIGCONT)
        assert foreign_thrust(3.0) > 0
        for pid in processes_naming(*vehicle):
            os.kill(pid, signal.SIGKILL)
        _, errors = mission.communicate(timeout=300)
        left = [] if wait_for(lambda: not processes_naming(str(out)), 30) else processes_naming(str(out))
    finally:
        kill_leftovers(out)
    assert mission.returncode == 1, errors[-2000:]
    assert not left, f"left behind: {left}"
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["phase"] == "ABORTED" and "vehicle_controller exited" in outcome["reason"], outcome
    timing = outcome["timing"]
    assert any("foreign" in key for key in timing["refused"]), timing["refused"]
    assert "2 nodes publish on thrusters/command_stamped" in (out / "logs" / "simulator.log").read_text()
    assert "thrusters" in timing["safe_state"], timing
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["final_phase"] == "ABORTED" and metrics["timing"]["refused"] == timing["refused"]
    info = subprocess.run([IAUV, "bag", "info", str(out / "bag")], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    for log in (out / "logs").iterdir():
        assert "Traceback" not in log.read_text(), log.name


def test_a_disk_too_small_for_the_bag_is_refused_before_anything_starts(tmp_path: Path) -> None:
    config = tmp_path / "big.yaml"
    config.write_text("mission: {bag_rate: 1000000000.0}\n")  # 1 PB/s of bag
    result = subprocess.run(
        [IAUV, "mission", "--config", str(config), "--out", str(tmp_path / "out")], capture_output=True, text=True
    )
    assert result.returncode == 2 and "MB free, a mission needs about" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
    assert not (tmp_path / "out" / "logs").exists()


def can_mount_a_file_system() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "--mount", "mount", "-t", "tmpfs", "tmpfs", "/mnt"], capture_output=True)
    return probe.returncode == 0


def limit_file_size() -> None:
    """In the mission's process, inherited by its nodes: no file grows past 40 MB (EFBIG; Python ignores
    SIGXFSZ), which the bag reaches within seconds and no other file does."""
    resource.setrlimit(resource.RLIMIT_FSIZE, (40 * 1024 * 1024, resource.RLIM_INFINITY))


def test_a_disk_that_fills_during_the_mission_ends_it_in_a_clean_abort(tmp_path: Path) -> None:
    """A 40 MB tmpfs of its own (in a mount namespace, as root), else a 40 MB file size limit."""
    config = tmp_path / "small-bag.yaml"
    config.write_text("mission: {bag_rate: 0.1}\n")  # passes the free-space check; the bag needs ~10 MB/s
    disk = tmp_path / "disk"
    disk.mkdir()
    out = disk / "out"
    mission = [IAUV, "mission", "--quiet", "--seed", "3", "--config", str(config), "--out", str(out)]
    try:
        if can_mount_a_file_system():
            copy = tmp_path / "copy"  # the tmpfs lives in the namespace of this shell only
            script = f'mount -t tmpfs -o size=40m tmpfs "{disk}" || exit 99; "$@"; code=$?; cp -a "{out}" "{copy}"; '
            script += "exit $code"
            command = ["unshare", "--mount", "sh", "-c", script, "sh", *mission]
            result = subprocess.run(command, capture_output=True, text=True, timeout=600)
        else:
            copy = out
            result = subprocess.run(mission, capture_output=True, text=True, timeout=600, preexec_fn=limit_file_size)
        left = [] if wait_for(lambda: not processes_naming(str(out)), 30) else processes_naming(str(out))
    finally:
        kill_leftovers(out)
    assert result.returncode == 1, result.stderr[-2000:]
    assert not left, f"left behind: {left}"
    assert "Traceback" not in result.stderr, result.stderr[-3000:]
    outcome = json.loads((copy / "mission.json").read_text())
    assert outcome["phase"] == "ABORTED" and "no room left for the bag" in outcome["reason"], outcome
    assert outcome["sim_time"] > 0.5, outcome  # it filled while running, not at the start
    assert not (copy / ".results-reserve").exists()
    metrics = json.loads((copy / "metrics.json").read_text())
    assert metrics["final_phase"] == "ABORTED"
    info = subprocess.run([IAUV, "bag", "info", str(copy / "bag")], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0 and "no summary" in info.stdout, info.stdout + info.stderr
    recorder_log = (copy / "logs" / "recorder.log").read_text()
    assert "no room for the bag" in recorder_log, recorder_log[-2000:]
    for log in (copy / "logs").iterdir():
        assert "Traceback" not in log.read_text(), log.name
