"""Readers shared by the nodes of a process (iauv_common.ros.shared_subscriptions): one reader per topic,
type and QoS, every node's callback served with each message, the messages of one wait handed out in
the order of the subscriptions as with a reader each, and the container sharing its nodes' readers."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import rclpy
from iauv_common.ros import shared_subscriptions
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import RELIABLE, SENSOR
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Int32, String

from tests.support.ros_harness import wait_for

pytestmark = pytest.mark.process
OTHER = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)  # RELIABLE's policies, another depth


@pytest.fixture
def context() -> Iterator[Context]:
    ctx = Context()
    rclpy.init(context=ctx)
    shared_subscriptions.enable()
    try:
        yield ctx
    finally:
        shared_subscriptions.disable()
        rclpy.try_shutdown(context=ctx)


def readers(node: LeanNode, topic: str) -> int:
    return len(node.get_subscriptions_info_by_topic(topic))


def test_nodes_subscribing_alike_share_one_reader_and_each_gets_every_message(context: Context) -> None:
    first, second = LeanNode("first", context=context), LeanNode("second", context=context)
    got: dict[str, list[Int32]] = {"first": [], "second": []}
    a = first.create_subscription(Int32, "tick", got["first"].append, RELIABLE)
    b = second.create_subscription(Int32, "tick", got["second"].append, RELIABLE)
    assert a is b and list(second.subscriptions) == []
    publisher = first.create_publisher(Int32, "tick", RELIABLE)
    assert wait_for(lambda: readers(first, "/tick") == 1 and publisher.get_subscription_count() == 1)
    executor = LeanExecutor(context=context)
    for node in (first, second):
        executor.add_node(node)
    for k in range(3):
        publisher.publish(Int32(data=k))
    assert wait_for(lambda: executor.spin_once(timeout_sec=0.05) or len(got["second"]) == 3)
    assert [m.data for m in got["first"]] == [m.data for m in got["second"]] == [0, 1, 2]
    assert all(x is y for x, y in zip(got["first"], got["second"], strict=True))  # taken once
    executor.shutdown()
    for node in (first, second):
        node.destroy_node()


def test_another_qos_type_or_kind_of_callback_and_raw_messages_get_a_reader_of_their_own(context: Context) -> None:
    first, second = LeanNode("first", context=context), LeanNode("second", context=context)
    first.create_subscription(Int32, "t", lambda _m: None, RELIABLE)
    second.create_subscription(Int32, "t", lambda _m: None, OTHER)
    second.create_subscription(Int32, "t", lambda _m, _info: None, RELIABLE)
    second.create_subscription(Int32, "t", lambda _m: None, RELIABLE, raw=True)
    second.create_subscription(Int32, "t", lambda _m: None, 10)  # a bare depth
    second.create_subscription(String, "u", lambda _m: None, RELIABLE)
    first.create_subscription(String, "u", lambda _m: None, RELIABLE)  # shared with the one above
    assert wait_for(lambda: readers(first, "/t") == 5 and readers(first, "/u") == 1)
    assert not shared_subscriptions.shareable(lambda _m: None, SENSOR, {"callback_group": object()})
    assert shared_subscriptions.shareable(lambda _m, k=1: None, SENSOR, {"raw": False})
    for node in (first, second):
        node.destroy_node()


def test_without_sharing_each_subscription_has_its_reader(context: Context) -> None:
    shared_subscriptions.disable()
    first, second = LeanNode("first", context=context), LeanNode("second", context=context)
    for node in (first, second):
        node.create_subscription(Int32, "tick", lambda _m: None, RELIABLE)
    assert wait_for(lambda: readers(first, "/tick") == 2)
    for node in (first, second):
        node.destroy_node()


def test_one_waits_messages_reach_the_callbacks_in_the_order_of_their_subscriptions(context: Context) -> None:
    """The navigation makes the tick's reader before the gripper subscribes to its fingertip force and
    then to the tick: the gripper still sees the force first, as with a reader each."""
    navigation, gripper = LeanNode("navigation", context=context), LeanNode("gripper", context=context)
    seen: list[str] = []
    navigation.create_subscription(Int32, "tick", lambda _m: seen.append("navigation: tick"), SENSOR)
    gripper.create_subscription(Int32, "force", lambda _m: seen.append("gripper: force"), SENSOR)
    gripper.create_subscription(Int32, "tick", lambda _m: seen.append("gripper: tick"), SENSOR)
    gripper.create_subscription(Int32, "phase", lambda _m, _info: seen.append("gripper: phase"), RELIABLE)
    publishers = {t: navigation.create_publisher(Int32, t, q) for t, q in (("tick", SENSOR), ("force", SENSOR))}
    publishers["phase"] = navigation.create_publisher(Int32, "phase", RELIABLE)
    assert wait_for(lambda: all(p.get_subscription_count() == 1 for p in publishers.values()))
    executor = LeanExecutor(context=context)
    for node in (navigation, gripper):
        executor.add_node(node)
    executor.spin_once(timeout_sec=0.1)  # the wait that sees the nodes added
    for topic in ("phase", "tick", "force"):  # out of order
        publishers[topic].publish(Int32(data=1))
    time.sleep(0.2)
    executor.spin_once(timeout_sec=1.0)
    assert seen == ["navigation: tick", "gripper: force", "gripper: tick", "gripper: phase"]
    executor.shutdown()
    for node in (navigation, gripper):
        node.destroy_node()


def test_a_shared_reader_serves_every_callback_under_rclpys_executor_too(context: Context) -> None:
    first, second = LeanNode("first", context=context), LeanNode("second", context=context)
    got: list[str] = []
    first.create_subscription(Int32, "tick", lambda _m: got.append("first"), RELIABLE)
    second.create_subscription(Int32, "tick", lambda _m: got.append("second"), RELIABLE)
    publisher = first.create_publisher(Int32, "tick", RELIABLE)
    assert wait_for(lambda: publisher.get_subscription_count() == 1)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(first)
    publisher.publish(Int32(data=1))
    assert wait_for(lambda: executor.spin_once(timeout_sec=0.05) or got == ["first", "second"])
    executor.shutdown()
    for node in (first, second):
        node.destroy_node()


def test_a_reader_destroyed_with_its_node_is_made_anew_for_the_next_subscription(context: Context) -> None:
    first = LeanNode("first", context=context)
    first.create_subscription(Int32, "tick", lambda _m: None, RELIABLE)
    first.destroy_node()
    second = LeanNode("second", context=context)
    subscription = second.create_subscription(Int32, "tick", lambda _m: None, RELIABLE)
    assert list(second.subscriptions) == [subscription]
    second.destroy_node()


LISTENERS = """
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import SENSOR
from sensor_msgs.msg import JointState


class Listener(LeanNode):
    def __init__(self, name):
        super().__init__(name)
        self.create_subscription(JointState, "joint_states", lambda _m: None, SENSOR)


class First(Listener):
    def __init__(self):
        super().__init__("first_listener")


class Second(Listener):
    def __init__(self):
        super().__init__("second_listener")
"""


def test_the_containers_nodes_share_their_readers(context: Context, tmp_path: Path) -> None:
    (tmp_path / "listeners.py").write_text(LISTENERS)
    shared_subscriptions.disable()  # the probe's own reader
    probe = LeanNode("probe", context=context)
    container = subprocess.Popen(
        [sys.executable, "-c", "from iauv_common.ros.container import main; main()"]
        + ["listeners:First", "listeners:Second", "--ros-args", "-r", "__ns:=/shared"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ["PYTHONPATH"]])},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:

        def listeners() -> set[str]:
            return {name for name, _ in probe.get_node_names_and_namespaces() if name.endswith("_listener")}

        assert wait_for(lambda: listeners() == {"first_listener", "second_listener"}, 60)
        assert wait_for(lambda: readers(probe, "/shared/joint_states") >= 1)
        time.sleep(0.5)  # a second reader, if there were one, would be seen by now
        infos = probe.get_subscriptions_info_by_topic("/shared/joint_states")
        assert [i.node_name for i in infos] == ["first_listener"]
    finally:
        container.terminate()
        container.wait(timeout=30)
        probe.destroy_node()
