"""A participant's part in the start-up handshake (docs/interfaces.md, "Start-up"): its
iauv_msgs/Readiness for stack/node_ready, and whether its publishers have matched their readers."""

from __future__ import annotations

from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSCompatibility, QoSProfile, qos_check_compatible
from rclpy.topic_endpoint_info import TopicEndpointInfo

from iauv_common import contract
from iauv_msgs.msg import Readiness


def readiness_of(node: Node, ready: bool, detail: str) -> Readiness:
    """`node`'s readiness, stamped now, with every topic it publishes (so that a recorder can subscribe
    to them before the first tick); `detail` says what it still waits for."""
    message = Readiness(node=node.get_fully_qualified_name(), ready=ready, detail=detail)
    message.published_topics = published_topics(node)
    message.contract_version = contract.CONTRACT_VERSION
    message.header.stamp = node.get_clock().now().to_msg()
    return message


def published_topics(node: Node) -> list[str]:
    """The topics `node` publishes, fully qualified and sorted, without ROS's own (contract.ROS_HOUSEKEEPING)."""
    return sorted({p.topic_name for p in node.publishers} - set(contract.ROS_HOUSEKEEPING))


def readers_not_matched(node: Node, publisher: Publisher) -> int:
    """How many readers of `publisher`'s topic that the graph shows, and that its QoS can serve, it has
    not matched yet (the matched count is anonymous: this many at least). A reader matches a writer a
    little before the writer matches it, and a volatile sample sent in between is lost to it. A reader
    asking for more than the publisher offers (transient local of a volatile writer, say) never
    matches, and is not waited for."""
    readers = node.get_subscriptions_info_by_topic(publisher.topic_name)
    return max(0, servable(publisher.qos_profile, readers) - publisher.get_subscription_count())


def servable(offered: QoSProfile, readers: list[TopicEndpointInfo]) -> int:
    """How many of `readers` a publisher offering `offered` can serve (rclpy's QoS compatibility check;
    a warning, which depends on the RMW, counts as served)."""
    return sum(qos_check_compatible(offered, r.qos_profile)[0] != QoSCompatibility.ERROR for r in readers)
