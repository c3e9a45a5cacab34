"""iauv_common.ros.readiness: a participant's Readiness, and the readers a publisher has still to match."""

from __future__ import annotations

import pytest
from iauv_common import contract
from iauv_common.ros.qos import LATCHED, RELIABLE, SENSOR
from iauv_common.ros.readiness import readers_not_matched, readiness_of, servable
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.topic_endpoint_info import TopicEndpointInfo
from std_msgs.msg import String

from tests.support.ros_harness import harness, wait_for

pytestmark = pytest.mark.process  # the ROS graph of a harness


def reader(qos: QoSProfile) -> TopicEndpointInfo:
    return TopicEndpointInfo(
        node_name="reader", node_namespace="/iauv", topic_type="std_msgs/msg/String", qos_profile=qos
    )


def test_a_reliable_volatile_publisher_serves_every_reader_but_one_asking_for_transient_local() -> None:
    assert servable(RELIABLE, [reader(RELIABLE), reader(SENSOR)]) == 2
    assert servable(RELIABLE, [reader(RELIABLE), reader(LATCHED)]) == 1
    assert servable(SENSOR, [reader(RELIABLE)]) == 0  # best effort cannot serve a reliable reader
    assert servable(LATCHED, [reader(LATCHED), reader(RELIABLE)]) == 2


def test_a_publisher_counts_its_servable_readers_until_it_has_matched_them_and_the_readiness_names_its_topics() -> None:
    with harness() as h:
        node = h.add(Node("writer", context=h.context))
        publisher = node.create_publisher(String, "iauv/some_topic", RELIABLE)
        assert readers_not_matched(node, publisher) == 0
        other = h.add(Node("reader", context=h.context))
        other.create_subscription(String, "iauv/some_topic", lambda _: None, LATCHED)  # never matched
        other.create_subscription(String, "iauv/some_topic", lambda _: None, RELIABLE)
        assert wait_for(lambda: len(node.get_subscriptions_info_by_topic(publisher.topic_name)) == 2)
        assert wait_for(lambda: readers_not_matched(node, publisher) == 0)
        assert publisher.get_subscription_count() == 1
        message = readiness_of(node, False, "something")
        assert message.node == node.get_fully_qualified_name() and not message.ready and message.detail == "something"
        assert "/iauv/some_topic" in message.published_topics and "/rosout" not in message.published_topics
        assert message.contract_version == contract.CONTRACT_VERSION
