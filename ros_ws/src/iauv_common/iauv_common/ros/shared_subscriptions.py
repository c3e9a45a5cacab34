"""Subscriptions shared by the nodes of one process: in a container (iauv_common.ros.container), the
subscriptions of its nodes to one topic with one message type and one QoS profile are one reader.

rclpy has no intra-process transport, so each subscription is a DDS reader of its own: a message the
simulator publishes reaches the container once per reader (the five ticked nodes' `joint_states`), and
a message one node publishes for three others goes to three readers in the publishing thread, which
wakes the executor for each. Sharing makes the first subscription of a (topic, type, QoS) the reader
and hands each message it takes to every subscriber's callback (`SharedReader`); the later
subscriptions add a callback to it and make no reader. A message is taken and converted to Python once
and the same object goes to every callback: callbacks must not change the messages they get (none of
ours does; the message types' own setters would not stop one).

The nodes of a process that shares readers live and die together, as a container's do: a node
destroyed before the others would leave its callbacks with the readers it shares (one destroyed with
the node that made it is not shared again: a later subscription makes a new one).

The executor hands the messages of one wait to the callbacks in the order the subscriptions were made,
shared or not (`sequence`), as it would with a reader each: a node that subscribed to its sensors
before the tick still sees them first (iauv_common.ros.ticked_node), also where another node made the
tick's reader earlier. The graph shows a shared reader under the node that made it, once.

Only what one reader can serve alike is shared: a message callback (not one that takes the message
info), no raw messages, no content filter, the default callback group and event handling, a QoSProfile
(not a bare depth). Sharing is for the whole process once `enable()` is called; the container calls it
before it makes its nodes, and a process that never calls it keeps a reader per subscription.
"""

from __future__ import annotations

import inspect
import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription


@dataclass(frozen=True)
class Subscriber:
    """A callback of a reader: its subscription's place in the order they were made, and whether it takes
    the message info as well (rclpy's WithMessageInfo; never for one of a shared reader)."""

    sequence: int
    callback: Callable[..., None]
    with_info: bool = False


@dataclass(eq=False)
class SharedReader:
    """The callback of a shared subscription: every subscriber's callback, in the order they subscribed."""

    node: Node  # the node that made the reader
    topic: str  # fully qualified
    msg_type: type
    qos: QoSProfile
    subscribers: list[Subscriber] = field(default_factory=list)
    subscription: Subscription | None = None  # the reader, once made

    def __call__(self, message: Any) -> None:
        for subscriber in self.subscribers:
            subscriber.callback(message)


class SubscriptionSharing:
    """The shared readers of a process, and the order of every subscription made while sharing is on."""

    def __init__(self) -> None:
        self.readers: list[SharedReader] = []
        self.sequences: dict[Subscription, int] = {}  # the subscriptions made with a reader of their own
        self._sequence = itertools.count()

    def next_sequence(self) -> int:
        return next(self._sequence)

    def reader(self, node: Node, topic: str, msg_type: type, qos: QoSProfile) -> SharedReader | None:
        """The shared reader of `topic` (fully qualified) with that type and QoS that serves `node`'s
        context, if one was made and is still there."""
        wanted = (topic, msg_type, qos, node.context)
        alive = (r for r in self.readers if r.subscription in r.node.subscriptions)
        return next((r for r in alive if (r.topic, r.msg_type, r.qos, r.node.context) == wanted), None)

    def subscribers(self, subscription: Subscription) -> list[Subscriber]:
        """The callbacks the messages `subscription` takes go to. A subscription made before sharing was
        on, or not through LeanNode, has sequence -1: its messages go first, in the executor's order."""
        if isinstance(subscription.callback, SharedReader):
            return subscription.callback.subscribers
        with_info = subscription._callback_type is Subscription.CallbackType.WithMessageInfo
        return [Subscriber(self.sequences.get(subscription, -1), subscription.callback, with_info)]


_sharing: SubscriptionSharing | None = None


def enable() -> SubscriptionSharing:
    """Share readers between the subscriptions made from now on in this process."""
    global _sharing
    if _sharing is None:
        _sharing = SubscriptionSharing()
    return _sharing


def disable() -> None:
    """Make a reader per subscription again (the readers made so far stay as they are)."""
    global _sharing
    _sharing = None


def active() -> SubscriptionSharing | None:
    return _sharing


def shareable(callback: Callable[..., None], qos: object, options: dict[str, object]) -> bool:
    """Whether a subscription with these arguments can be served by a shared reader (module docstring):
    `options` are create_subscription's keyword arguments other than event_callbacks; the callback
    must take the message alone (rclpy's own test of a callback's kind)."""
    if not isinstance(qos, QoSProfile) or any(v not in (None, False) for v in options.values()):
        return False
    try:
        inspect.signature(callback).bind(object())
    except (TypeError, ValueError):
        return False
    return True
