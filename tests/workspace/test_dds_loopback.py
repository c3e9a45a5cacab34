"""No DDS packet leaves loopback while two of our processes talk.

Capture: raw AF_PACKET sockets (Linux, needs CAP_NET_RAW; no tcpdump on these machines) on every
interface. RTPS packets are recognised by their "RTPS" protocol magic. The same capture on `lo` must see
the two processes' RTPS traffic, which shows that the method sees DDS when there is some.
"""

from __future__ import annotations

import os
import select
import socket
import subprocess
import time
from pathlib import Path

import pytest

from iauv_tools.environment import REPO

pytestmark = pytest.mark.process

IAUV = str(REPO / "scripts" / "iauv")
ETH_P_ALL = 0x0003
TALKER = (
    "import rclpy, time\nfrom std_msgs.msg import String\nrclpy.init(); n = rclpy.create_node('talker')\n"
    "p = n.create_publisher(String, '/chatter', 10)\nend = time.monotonic() + 6\n"
    "while time.monotonic() < end: p.publish(String(data='hello')); rclpy.spin_once(n, timeout_sec=0.1)\n"
)
LISTENER = (
    "import rclpy, time\nfrom std_msgs.msg import String\nrclpy.init(); n = rclpy.create_node('listener')\n"
    "got = []\nn.create_subscription(String, '/chatter', got.append, 10)\nend = time.monotonic() + 6\n"
    "while time.monotonic() < end: rclpy.spin_once(n, timeout_sec=0.1)\nprint(len(got))\n"
)


def interfaces() -> list[str]:
    """Interfaces that can carry packets (a down one cannot; loopback reports "unknown")."""
    return sorted(p.name for p in Path("/sys/class/net").iterdir() if (p / "operstate").read_text().strip() != "down")


def capture_sockets() -> dict[str, socket.socket]:
    sockets = {}
    for name in interfaces():
        s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(ETH_P_ALL))
        s.bind((name, 0))
        s.setblocking(False)
        sockets[name] = s
    return sockets


def test_dds_traffic_stays_on_loopback() -> None:
    others = [name for name in interfaces() if name != "lo"]
    if not others:
        pytest.skip("this machine has no interface up but loopback: nothing to leave by")
    try:
        sockets = capture_sockets()
    except PermissionError:
        pytest.skip("raw packet capture needs CAP_NET_RAW, which this test process lacks (and no capture tool)")
    env = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    rtps = dict.fromkeys(sockets, 0)
    packets = dict.fromkeys(sockets, 0)
    try:
        listener = subprocess.Popen(
            [IAUV, "exec", "python", "-c", LISTENER], stdout=subprocess.PIPE, text=True, env=env
        )
        talker = subprocess.Popen([IAUV, "exec", "python", "-c", TALKER], env=env)
        end = time.monotonic() + 10.0
        by_fd = {s.fileno(): name for name, s in sockets.items()}
        while time.monotonic() < end and (listener.poll() is None or talker.poll() is None):
            ready, _, _ = select.select(list(by_fd), [], [], 0.1)
            for fd in ready:
                name = by_fd[fd]
                while True:
                    try:
                        frame = sockets[name].recv(65535)
                    except BlockingIOError:
                        break
                    packets[name] += 1
                    rtps[name] += b"RTPS" in frame
        heard = int(listener.communicate(timeout=30)[0].strip() or 0)
        talker.wait(30)
    finally:
        for s in sockets.values():
            s.close()
    assert heard > 0, "the two processes did not talk"
    assert rtps["lo"] > 0, "the capture saw no RTPS on loopback either: it cannot be trusted"
    leaked = {name: rtps[name] for name in others if rtps[name]}
    assert not leaked, f"RTPS packets on {leaked} (packets seen per interface: {packets})"
