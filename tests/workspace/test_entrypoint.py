"""`scripts/iauv` as a user meets it: help at every level, bad input, the environment it sets."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

from iauv_tools import cli
from iauv_tools.environment import REPO

pytestmark = pytest.mark.process

IAUV = str(REPO / "scripts" / "iauv")
# How long a probe waits for a node started beside it [s]: its imports and the simulator's model take a
# few seconds on an idle machine, but beside three campaigns the simulator's test once failed with 60 s
# for its /clock and 30 s for its shutdown (which of the two ran out was not recorded).
PATIENCE = 240.0


def iauv(*arguments: str, env: dict[str, str] | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([IAUV, *arguments], capture_output=True, text=True, timeout=timeout, env=env)


def subcommands() -> list[str]:
    parser = cli.build_parser()
    action = next(a for a in parser._actions if a.dest == "command")
    return sorted(action.choices)


def test_every_subcommand_has_help() -> None:
    assert iauv("--help").returncode == 0
    for name in subcommands():
        result = iauv(name, "--help")
        assert result.returncode == 0 and "usage: scripts/iauv" in result.stdout, name
    assert iauv("bag", "info", "--help").returncode == 0


def test_an_unknown_subcommand_is_a_clear_error() -> None:
    result = iauv("fly")
    assert result.returncode == 2 and "invalid choice: 'fly'" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize(
    "arguments, message",
    [
        (("run", "iauv_nothing", "simulator"), "unknown package 'iauv_nothing'"),
        (("run", "iauv_sim", "teleporter"), "package 'iauv_sim' has no executable 'teleporter'; it has: simulator"),
        (("exec", "no-such-program-here"), "command not found: no-such-program-here"),
    ],
)
def test_unknown_packages_executables_and_programs_are_clear_errors(arguments: tuple[str, ...], message: str) -> None:
    result = iauv(*arguments)
    assert result.returncode != 0 and message in result.stderr and "Traceback" not in result.stderr


def test_the_environment_imports_everything_the_stack_needs() -> None:
    result = iauv("exec", "python", "-c", "import rclpy, pinocchio, cv2, rosbags, mcap, iauv_msgs.msg; print('ok')")
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def test_dds_discovery_is_localhost_unless_the_user_says_otherwise() -> None:
    probe = ("python", "-c", "import os; print(os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'])")
    env = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    assert iauv("exec", *probe, env=env).stdout.strip() == "LOCALHOST"
    assert iauv("exec", *probe, env=env | {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}).stdout.strip() == "SUBNET"


def test_this_session_has_a_domain_of_its_own() -> None:
    assert os.environ.get("ROS_DOMAIN_ID", "").isdigit() and int(os.environ["ROS_DOMAIN_ID"]) != 0


def test_run_starts_the_simulator_node_and_ctrl_c_stops_it_cleanly() -> None:
    process = subprocess.Popen(
        [IAUV, "run", "iauv_sim", "simulator", "--ros-args", "-p", "stepping:=realtime"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    probe = (
        "import rclpy, time\n"
        "from rosgraph_msgs.msg import Clock\n"
        "rclpy.init(); n = rclpy.create_node('probe'); got = []\n"
        "n.create_subscription(Clock, '/clock', got.append, 10)\n"
        f"end = time.monotonic() + {PATIENCE}\n"
        "while not got and time.monotonic() < end: rclpy.spin_once(n, timeout_sec=0.1)\n"
        "print('clock' if got else 'silent')\n"
    )
    try:
        result = iauv("exec", "python", "-c", probe, timeout=PATIENCE + 60)
        assert result.stdout.strip() == "clock", result.stderr
    finally:
        time.sleep(0.5)
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=60)
    assert process.returncode == 0, output[-2000:]
    assert "Traceback" not in output


def test_options_after_test_go_to_pytest() -> None:
    result = iauv("test", "--collect-only", "-q", "tests/workspace/test_setup_state.py")
    assert result.returncode == 0 and "test_an_interrupted_build_is_redone_from_clean" in result.stdout


def test_run_starts_the_sequencer_alone_and_it_says_what_the_stack_waits_for() -> None:
    process = subprocess.Popen(
        [IAUV, "run", "iauv_mission", "sequencer", "--ros-args", "-r", "__ns:=/iauv"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    probe = (
        "import rclpy, time\n"
        "from iauv_common.ros.qos import LATCHED\n"
        "from iauv_msgs.msg import Readiness\n"
        "rclpy.init(); n = rclpy.create_node('probe'); got = []\n"
        "n.create_subscription(Readiness, '/iauv/stack/ready', got.append, LATCHED)\n"
        f"end = time.monotonic() + {PATIENCE}\n"
        "while not got and time.monotonic() < end: rclpy.spin_once(n, timeout_sec=0.1)\n"
        "print(got[-1].ready, got[-1].detail) if got else print('silent')\n"
    )
    try:
        result = iauv("exec", "python", "-c", probe, timeout=PATIENCE + 60)
    finally:
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=60)
    assert result.stdout.startswith("False "), result.stdout + result.stderr
    assert "/iauv/navigation (not started)" in result.stdout and "robot_description" in result.stdout
    assert process.returncode == 0 and "Traceback" not in output, output[-2000:]
