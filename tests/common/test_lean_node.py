"""The base of our nodes (iauv_common.ros.lean_node): no parameter services, one QoS event handler per
subscription and none per publisher, and reliable publishers that keep a deep history for readers
that fall behind (a recorder once lost 24 ticks to a 10-sample writer history)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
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
