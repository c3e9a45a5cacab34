"""The graph, live, over the Foxglove WebSocket protocol (foxglove-sdk): every topic as the CDR bytes it
was published with and its `ros2msg` schema (the bag's own definitions, iauv_common.message_definitions),
so that Foxglove (or any client of the protocol) decodes it as it decodes a bag.

The bridge subscribes to each topic as the recorder does (a QoS that matches every publisher, topics
that appear later picked up twice a second) and takes raw messages, never deserialising one. Images
are throttled to `image_rate` per topic (the camera's 10 Hz frames are 300 kB each). Messages are
stamped with the bridge's ROS clock (sim time in missions). It binds 127.0.0.1 unless told otherwise:
on another address anyone who reaches the port sees every topic (the protocol has no authentication).
"""

from __future__ import annotations

import time

import foxglove
from iauv_common import contract
from iauv_common.message_definitions import known, ros2msg_definition
from iauv_common.ros.lean_node import LeanNode
from rclpy.clock import Clock, ClockType

from iauv_tools.bags.recorder import message_class, offered_qos

SKIP = set(contract.ROS_HOUSEKEEPING)
IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")


class LiveBridge(LeanNode):
    def __init__(self, server: foxglove.WebSocketServer, image_rate: float, **options: object) -> None:
        super().__init__("live", namespace="iauv_tools", **options)
        self.server = server
        self.image_period = 1.0 / image_rate if image_rate > 0 else float("inf")
        self.channels: dict[str, foxglove.Channel] = {}
        self.last_image: dict[str, float] = {}
        self.unknown: set[str] = set()
        self.forwarded = 0
        self.discover()
        self.create_timer(0.5, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.channels or topic in self.unknown or topic in SKIP:
                continue
            msgtype = types[0]
            if not known(msgtype):
                self.unknown.add(topic)
                self.get_logger().warning(f"{topic}: unknown message type {msgtype}, not served")
                continue
            profile, offered = offered_qos(self, topic)
            if not offered:
                continue
            schema = foxglove.Schema(name=msgtype, encoding="ros2msg", data=ros2msg_definition(msgtype).encode())
            self.channels[topic] = foxglove.Channel(topic, message_encoding="cdr", schema=schema)
            image = msgtype in IMAGE_TYPES
            self.create_subscription(message_class(msgtype), topic, self._forward(topic, image), profile, raw=True)

    def _forward(self, topic: str, image: bool):  # noqa: ANN202 - a subscription callback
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
