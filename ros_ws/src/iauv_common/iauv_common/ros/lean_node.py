"""The base of every node of ours: a node with only the entities it needs, so that each wait of the
executor stays cheap (iauv_common.ros.executor; `scripts/iauv bench executor` measures it).

- No parameter services: parameters are read once at start, validated and frozen
  (iauv_common.validation); a service could change nothing, and its seven services per node would be
  visited by every wait.
- One QoS event handler per subscription instead of rclpy's two per publisher and subscription: the
  warning that a publisher offers an incompatible QoS (a reliable reader and a best-effort simulator,
  say), naming the topic. A publisher's incompatibility is reported on the reader's side.
"""

from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import qos_policy_name_from_kind


class LeanNode(Node):
    def __init__(self, name: str, **node_options: object) -> None:
        super().__init__(name, **{"start_parameter_services": False, **node_options})

    def create_subscription(self, *args: object, event_callbacks: object = None, **kwargs: object) -> object:
        if event_callbacks is None:
            topic = str(args[1] if len(args) > 1 else kwargs["topic"])

            def incompatible(event: object) -> None:
                policy = qos_policy_name_from_kind(event.last_policy_kind)
                self.get_logger().warning(f"{topic}: a publisher offers an incompatible QoS ({policy})")

            event_callbacks = SubscriptionEventCallbacks(incompatible_qos=incompatible, use_default_callbacks=False)
        return super().create_subscription(*args, event_callbacks=event_callbacks, **kwargs)

    def create_publisher(self, *args: object, event_callbacks: object = None, **kwargs: object) -> object:
        if event_callbacks is None:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)
