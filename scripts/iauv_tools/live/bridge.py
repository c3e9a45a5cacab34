"""The graph, live, over the Foxglove WebSocket protocol (foxglove-sdk): every topic as the CDR bytes it
was published with and its `ros2msg` schema (the bag's own definitions, iauv_common.message_definitions),
so that Foxglove (or any client of the protocol) decodes it as it decodes a bag.

Every topic of the graph is advertised (topics that appear later are picked up twice a second), but
the bridge subscribes to a topic only while some client watches it, as foxglove_bridge does: a topic
nobody looks at costs nothing. The subscription takes a QoS that matches every publisher, as the
recorder's does, and raw messages, never deserialising one. When a client subscribes to a latched
topic (robot_description, /tf_static), the bridge subscribes to it afresh, so that the publishers'
kept samples reach a client that connected late. Images are throttled to `image_rate` per topic (the
camera's 10 Hz frames are 300 kB each). Messages are stamped with the bridge's ROS clock (sim time in
missions). It binds 127.0.0.1 unless told otherwise: on another address anyone who reaches the port
sees every topic (the protocol has no authentication).
"""

from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Callable

import foxglove
from foxglove.websocket import ChannelView, Client, ServerListener
from iauv_common import contract
from iauv_common.message_definitions import known, ros2msg_definition
from iauv_common.ros.lean_node import LeanNode
from rclpy.clock import Clock, ClockType
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.subscription import Subscription

from iauv_tools.bags.recorder import offered_qos
from iauv_tools.bags.replay import message_class

SKIP = set(contract.ROS_HOUSEKEEPING)
IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")
DISCOVERY_PERIOD = 0.5  # [s] new topics of the graph
INTEREST_PERIOD = 0.1  # [s] how soon a client's subscription reaches the graph


class ClientInterest(ServerListener):
    """Which topics the connected clients watch, and which latched ones a client newly asked for.
    The server calls it on its own threads; the bridge reads it on the executor's."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.watchers: Counter[str] = Counter()
        self.fresh: set[str] = set()

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        with self.lock:
            self.watchers[channel.topic] += 1
            self.fresh.add(channel.topic)

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        with self.lock:
            self.watchers[channel.topic] -= 1
            if self.watchers[channel.topic] <= 0:
                del self.watchers[channel.topic]

    def take(self) -> tuple[set[str], set[str]]:
        """The watched topics, and those subscribed to since the last call."""
        with self.lock:
            fresh, self.fresh = self.fresh, set()
            return set(self.watchers), fresh


class LiveBridge(LeanNode):
    def __init__(
        self, server: foxglove.WebSocketServer, interest: ClientInterest, image_rate: float, **options: object
    ) -> None:
        super().__init__("live", namespace="iauv_tools", **options)
        self.server = server
        self.interest = interest
        self.image_period = 1.0 / image_rate if image_rate > 0 else float("inf")
        self.channels: dict[str, foxglove.Channel] = {}
        self.types: dict[str, str] = {}
        self.subscribed: dict[str, Subscription] = {}
        self.last_image: dict[str, float] = {}
        self.unknown: set[str] = set()
        self.forwarded = 0
        self.discover()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(DISCOVERY_PERIOD, self.discover, clock=steady)
        self.create_timer(INTEREST_PERIOD, self.follow_interest, clock=steady)

    def discover(self) -> None:
        """Advertise every topic of the graph with a known type."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self.channels or topic in self.unknown or topic in SKIP:
                continue
            msgtype = types[0]
            if not known(msgtype):
                self.unknown.add(topic)
                self.get_logger().warning(f"{topic}: unknown message type {msgtype}, not served")
                continue
            schema = foxglove.Schema(name=msgtype, encoding="ros2msg", data=ros2msg_definition(msgtype).encode())
            self.channels[topic] = foxglove.Channel(topic, message_encoding="cdr", schema=schema)
            self.types[topic] = msgtype

    def follow_interest(self) -> None:
        """Subscribe to the topics clients watch, drop the others; renew latched ones asked for anew."""
        watched, fresh = self.interest.take()
        for topic in set(self.subscribed) - watched:
            self.destroy_subscription(self.subscribed.pop(topic))
        for topic in watched & set(self.channels):
            if topic in self.subscribed and topic not in fresh:
                continue
            profile, offered = offered_qos(self, topic)
            if not offered:
                continue  # its publishers are gone
            if topic in self.subscribed:
                if profile.durability != DurabilityPolicy.TRANSIENT_LOCAL:
                    continue
                self.destroy_subscription(self.subscribed.pop(topic))
            self.subscribed[topic] = self.subscribe(topic, profile)

    def subscribe(self, topic: str, profile: QoSProfile) -> Subscription:
        msgtype = self.types[topic]
        forward = self._forward(topic, msgtype in IMAGE_TYPES)
        return self.create_subscription(message_class(msgtype), topic, forward, profile, raw=True)

    def _forward(self, topic: str, image: bool) -> Callable[[bytes], None]:
        channel = self.channels[topic]

        def forward(data: bytes) -> None:
            if image:
                now = time.monotonic()
                if now - self.last_image.get(topic, -float("inf")) < self.image_period:
                    return
                self.last_image[topic] = now
            channel.log(data, log_time=self.get_clock().now().nanoseconds)
            self.forwarded += 1

        return forward
