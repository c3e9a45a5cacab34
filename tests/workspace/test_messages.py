"""Every iauv_msgs type crosses a process boundary intact, and round-trips through rosbags' typestore
built from the installed .msg files (so bags hold them)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from ament_index_python.packages import get_package_share_directory
from iauv_common.message_definitions import stack_typestore
from rclpy.context import Context
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message

from iauv_tools.environment import REPO
from tests.support.populated import message_class, populated

pytestmark = pytest.mark.process

NAMES = sorted(p.stem for p in (Path(get_package_share_directory("iauv_msgs")) / "msg").glob("*.msg"))
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)

PUBLISHER = f"""
import sys, time, rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from tests.support.populated import message_class, populated
qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
rclpy.init()
node = rclpy.create_node("message_source")
publishers = []
for name in {NAMES!r}:
    cls = message_class("iauv_msgs/" + name)
    publisher = node.create_publisher(cls, "/types/" + name, qos)
    publisher.publish(populated(cls))
    publishers.append(publisher)
print("published", flush=True)
end = time.monotonic() + 60
while time.monotonic() < end:
    rclpy.spin_once(node, timeout_sec=0.1)
"""


def test_there_are_the_types_the_contract_and_the_stack_need() -> None:
    assert {"ContactArray", "Contact", "GraspPlan", "GraspContact", "MissionPhase"} <= set(NAMES)


def test_every_type_goes_between_two_processes_intact() -> None:
    source = subprocess.Popen([sys.executable, "-c", PUBLISHER], cwd=REPO, stdout=subprocess.PIPE, text=True)
    context = Context()
    rclpy.init(context=context)
    received: dict[str, object] = {}
    try:
        assert source.stdout.readline().strip() == "published"
        node = rclpy.create_node("message_sink", context=context)
        for name in NAMES:
            node.create_subscription(
                message_class(f"iauv_msgs/{name}"),
                f"/types/{name}",
                lambda m, n=name: received.setdefault(n, m),
                LATCHED,
            )
        executor = rclpy.executors.SingleThreadedExecutor(context=context)
        executor.add_node(node)
        end = time.monotonic() + 30
        while len(received) < len(NAMES) and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.1)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
        source.kill()
        source.wait()
    assert sorted(received) == NAMES
    for name, message in received.items():
        assert message == populated(message_class(f"iauv_msgs/{name}")), name


@pytest.mark.parametrize("name", NAMES)
def test_every_type_round_trips_through_the_rosbags_typestore(name: str) -> None:
    cls = message_class(f"iauv_msgs/{name}")
    original = populated(cls)
    raw = serialize_message(original)
    store = stack_typestore()
    decoded = store.deserialize_cdr(raw, f"iauv_msgs/msg/{name}")
    again = bytes(store.serialize_cdr(decoded, f"iauv_msgs/msg/{name}"))
    # same layout (CDR alignment padding bytes are unspecified, so not compared), same content
    assert len(again) == len(raw)
    assert deserialize_message(again, cls) == original
