"""The base of our nodes (iauv_common.ros.lean_node): no parameter services, one QoS event handler per
subscription and none per publisher, reliable publishers that keep a deep history for readers
that fall behind (a recorder once lost 24 ticks to a 10-sample writer history), and work off the
critical path deferred by a lean executor and done at once without one."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import LATCHED, RELIABLE, RELIABLE_PUBLISHER_DEPTH, SENSOR
from std_msgs.msg import Int32

from tests.support.ros_harness import lean_node

pytestmark = pytest.mark.process


@pytest.fixture
def node() -> Iterator[LeanNode]:
    with lean_node("lean") as node:
        yield node


def test_reliable_publishers_keep_a_deep_history_and_the_others_keep_their_profile(node: LeanNode) -> None:
    assert node.create_publisher(Int32, "a", RELIABLE).qos_profile.depth == RELIABLE_PUBLISHER_DEPTH
    assert node.create_publisher(Int32, "b", 10).qos_profile.depth == RELIABLE_PUBLISHER_DEPTH
    assert node.create_publisher(Int32, "c", qos_profile=RELIABLE).qos_profile.depth == RELIABLE_PUBLISHER_DEPTH
    assert node.create_publisher(Int32, "d", LATCHED).qos_profile.depth == 1
    assert node.create_publisher(Int32, "e", SENSOR).qos_profile.depth == SENSOR.depth
    assert node.create_subscription(Int32, "a", lambda _m: None, RELIABLE).qos_profile.depth == RELIABLE.depth


def test_no_parameter_services_and_one_event_handler_per_subscription(node: LeanNode) -> None:
    node.create_publisher(Int32, "p", RELIABLE)
    node.create_subscription(Int32, "s", lambda _m: None, RELIABLE)
    assert list(node.services) == []
    assert len(list(node.waitables)) == 1


def test_off_path_work_waits_for_a_lean_executor_and_runs_at_once_without_one(node: LeanNode) -> None:
    done: list[str] = []
    node.off_path(lambda: done.append("alone"))
    assert done == ["alone"]
    executor = LeanExecutor(context=node.context)
    executor.add_node(node)
    node.off_path(lambda: done.append("deferred"))
    assert done == ["alone"]
    for _ in range(10):  # the first wait sees the node added: something ready, so the work waits
        executor.spin_once(timeout_sec=0.01)
    assert done == ["alone", "deferred"]
    executor.shutdown()
