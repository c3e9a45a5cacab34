"""The base of every node of ours: a node with only the entities it needs, so that each wait of the
executor stays cheap (iauv_common.ros.executor; `scripts/iauv bench executor` measures it).

- No parameter services: parameters are read once at start, validated and frozen
  (iauv_common.validation); a service could change nothing, and its seven services per node would be
  visited by every wait. No ~/get_type_description service either (the types are the standard ones
  and ours, whose definitions every bag carries).
- One QoS event handler per subscription instead of rclpy's two per publisher and subscription: the
  warning that a publisher offers an incompatible QoS (a reliable reader and a best-effort simulator,
  say), naming the topic. A publisher's incompatibility is reported on the reader's side.
- Reliable volatile publishers keep RELIABLE_PUBLISHER_DEPTH samples for readers that fall behind
  (iauv_common.ros.qos says why), whatever depth their profile gives.
- In a process that shares readers (a container: iauv_common.ros.shared_subscriptions), a subscription
  to a topic another of its nodes reads with the same type and QoS adds a callback to that reader.
- `off_path(work)`: what nothing in the stack waits for (a state, a reference, /tf) is built and
  published once the process has nothing else ready (iauv_common.ros.executor's `defer`), so that in a
  container every node's command of a tick is out first.
"""

from __future__ import annotations

from collections.abc import Callable

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_policy_name_from_kind
from rclpy.subscription import Subscription
from rclpy.type_description_service import START_TYPE_DESCRIPTION_SERVICE_PARAM

from iauv_common.ros import shared_subscriptions
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.qos import RELIABLE_PUBLISHER_DEPTH


class LeanNode(Node):
    def __init__(self, name: str, **node_options: object) -> None:
        overrides = list(node_options.pop("parameter_overrides", None) or [])
        if not any(p.name == START_TYPE_DESCRIPTION_SERVICE_PARAM for p in overrides):
            overrides.append(Parameter(START_TYPE_DESCRIPTION_SERVICE_PARAM, value=False))
        options = {"start_parameter_services": False, **node_options, "parameter_overrides": overrides}
        super().__init__(name, **options)

    def off_path(self, work: Callable[[], None]) -> None:
        """Run `work` (which reads nothing the node changes later) when the node's executor, a
        LeanExecutor, has nothing else ready; at once under any other executor, or none."""
        executor = self.executor
        if isinstance(executor, LeanExecutor):
            executor.defer(work)
        else:
            work()

    def create_subscription(
        self,
        msg_type: type,
        topic: str,
        callback: Callable[..., None],
        qos_profile: QoSProfile | int,
        *,
        event_callbacks: SubscriptionEventCallbacks | None = None,
        **options: object,
    ) -> Subscription:
        """rclpy's, with the one QoS event handler (module docstring); in a process that shares readers
        (iauv_common.ros.shared_subscriptions), a subscription another node of it already reads alike
        adds its callback to that reader."""
        lean_events = event_callbacks is None
        if lean_events:

            def incompatible(event: object) -> None:
                policy = qos_policy_name_from_kind(event.last_policy_kind)
                self.get_logger().warning(f"{topic}: a publisher offers an incompatible QoS ({policy})")

            event_callbacks = SubscriptionEventCallbacks(incompatible_qos=incompatible, use_default_callbacks=False)
        sharing = shared_subscriptions.active()
        if sharing is None or not (lean_events and shared_subscriptions.shareable(callback, qos_profile, options)):
            subscription = super().create_subscription(
                msg_type, topic, callback, qos_profile, event_callbacks=event_callbacks, **options
            )
            if sharing is not None:
                sharing.sequences[subscription] = sharing.next_sequence()
            return subscription
        subscriber = shared_subscriptions.Subscriber(sharing.next_sequence(), callback)
        resolved = self.resolve_topic_name(topic)
        reader = sharing.reader(self, resolved, msg_type, qos_profile)
        if reader is None:
            reader = shared_subscriptions.SharedReader(self, resolved, msg_type, qos_profile)
            reader.subscription = super().create_subscription(
                msg_type, topic, reader, qos_profile, event_callbacks=event_callbacks, **options
            )
            sharing.readers.append(reader)
        reader.subscribers.append(subscriber)
        return reader.subscription

    def create_publisher(self, *args: object, event_callbacks: object = None, **kwargs: object) -> object:
        if event_callbacks is None:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        args = list(args)
        if len(args) > 2:
            args[2] = deeper(args[2])
        elif "qos_profile" in kwargs:
            kwargs["qos_profile"] = deeper(kwargs["qos_profile"])
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)


def deeper(qos: object) -> object:
    """A reliable volatile KEEP_LAST profile (or a bare depth) with at least RELIABLE_PUBLISHER_DEPTH of history."""
    if isinstance(qos, int):
        qos = QoSProfile(depth=qos)
    if (
        isinstance(qos, QoSProfile)
        and qos.reliability == ReliabilityPolicy.RELIABLE
        and qos.durability == DurabilityPolicy.VOLATILE
        and qos.history == HistoryPolicy.KEEP_LAST
        and qos.depth < RELIABLE_PUBLISHER_DEPTH
    ):
        return QoSProfile(
            depth=RELIABLE_PUBLISHER_DEPTH,
            reliability=qos.reliability,
            durability=qos.durability,
            history=qos.history,
            liveliness=qos.liveliness,
            liveliness_lease_duration=qos.liveliness_lease_duration,
        )
    return qos
