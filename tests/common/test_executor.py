"""The lean executor (iauv_common.ros.executor): callbacks of one wait in creation order, entities added
and destroyed while it spins, a shutdown from another thread while it waits (which once freed the
wait set's guard condition under rcl_wait and crashed the process), QoS events polled, not waited on
at every wait, and deferred work after what is ready, but not later than its limit."""

from __future__ import annotations

import threading
import time
from contextlib import suppress

import pytest
import rclpy
from iauv_common.ros.executor import DEFERRAL_LIMIT, EVENT_POLL_PERIOD, LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from rclpy.context import Context
from rclpy.event_handler import EventHandler, SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from std_msgs.msg import Int32

from tests.support.ros_harness import wait_for

pytestmark = pytest.mark.process
RELIABLE_DEPTH_1 = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)


@pytest.fixture
def context():
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)


def _spin(executor: LeanExecutor) -> threading.Thread:
    def run() -> None:
        with suppress(ExternalShutdownException):
            executor.spin()

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread


def _spin_one_wait_after(executor: LeanExecutor, publishers: list[Publisher]) -> None:
    """One message published on each of `publishers`, in their order, all delivered before one wait of
    `executor`, which then spins once."""
    for publisher in publishers:
        publisher.publish(Int32(data=1))
    time.sleep(0.2)
    executor.spin_once(timeout_sec=1.0)


def test_messages_of_one_wait_are_handled_in_subscription_order(context: Context) -> None:
    node = LeanNode("order", context=context)
    seen: list[str] = []
    publishers = {}
    for name in ("first", "second", "third"):
        node.create_subscription(Int32, name, lambda _m, n=name: seen.append(n), 10)
        publishers[name] = node.create_publisher(Int32, name, 10)
    executor = LeanExecutor(context=context)
    executor.add_node(node)
    wait_for(lambda: all(p.get_subscription_count() == 1 for p in publishers.values()))
    _spin_one_wait_after(executor, [publishers[name] for name in ("third", "first", "second")])  # out of order
    assert seen == ["first", "second", "third"]
    executor.shutdown()
    node.destroy_node()


def test_a_subscription_made_while_spinning_is_served_and_a_destroyed_one_is_not(context: Context) -> None:
    node = LeanNode("changes", context=context)
    executor = LeanExecutor(context=context)
    executor.add_node(node)
    thread = _spin(executor)
    got: list[int] = []
    subscription = node.create_subscription(Int32, "late", lambda m: got.append(m.data), 10)
    publisher = node.create_publisher(Int32, "late", 10)
    assert wait_for(lambda: publisher.get_subscription_count() == 1)
    publisher.publish(Int32(data=7))
    assert wait_for(lambda: got == [7])
    node.destroy_subscription(subscription)
    assert wait_for(lambda: publisher.get_subscription_count() == 0)
    publisher.publish(Int32(data=8))
    time.sleep(0.2)
    assert got == [7]
    executor.shutdown()
    thread.join(5.0)
    assert not thread.is_alive()
    node.destroy_node()


def test_a_timer_fires_and_a_shutdown_from_another_thread_ends_the_spin_every_time(context: Context) -> None:
    node = LeanNode("timers", context=context)
    ticks: list[int] = []
    node.create_timer(0.001, lambda: ticks.append(1))
    node.create_subscription(Int32, "busy", lambda _m: None, 10)
    for _ in range(30):  # the spinning thread is inside rcl_wait, or between waits, when shutdown comes
        executor = LeanExecutor(context=context)
        executor.add_node(node)
        thread = _spin(executor)
        before = len(ticks)
        assert wait_for(lambda before=before: len(ticks) > before)
        assert executor.shutdown(timeout_sec=5.0)
        thread.join(5.0)
        assert not thread.is_alive()
    node.destroy_node()


def test_a_qos_event_is_delivered_by_its_next_poll_though_nothing_else_wakes_the_executor(context: Context) -> None:
    node = LeanNode("events", context=context)
    incompatible: list[str] = []
    callbacks = SubscriptionEventCallbacks(incompatible_qos=lambda _e: incompatible.append("qos"))
    node.create_subscription(Int32, "strict", lambda _m: None, RELIABLE_DEPTH_1, event_callbacks=callbacks)
    executor = LeanExecutor(context=context)
    executor.add_node(node)
    thread = _spin(executor)
    time.sleep(2 * EVENT_POLL_PERIOD)  # the executor is idle in its wait: no message, no timer
    node.create_publisher(Int32, "strict", qos_profile_sensor_data)  # best effort offered to a reliable reader
    assert wait_for(lambda: incompatible)
    executor.shutdown()
    thread.join(5.0)
    node.destroy_node()


def test_waits_between_event_polls_leave_the_event_handlers_out(context: Context) -> None:
    node = LeanNode("quiet", context=context)
    node.create_subscription(Int32, "often", lambda _m: None, 10)
    publisher = node.create_publisher(Int32, "often", 10)
    executor = LeanExecutor(context=context)
    executor.add_node(node)
    assert wait_for(lambda: publisher.get_subscription_count() == 1)
    (handler,) = [w for w in node.waitables if isinstance(w, EventHandler)]
    added: list[int] = []
    original = handler.add_to_wait_set
    handler.add_to_wait_set = lambda wait_set: (added.append(1), original(wait_set))
    waits = 20
    started = time.monotonic()
    for data in range(waits):
        publisher.publish(Int32(data=data))
        executor.spin_once(timeout_sec=1.0)
    polls_due = 1 + int((time.monotonic() - started) / EVENT_POLL_PERIOD)  # the first wait, then one a period
    assert 1 <= len(added) <= polls_due
    assert len(added) < waits
    executor.shutdown()
    node.destroy_node()


def test_deferred_work_runs_after_the_messages_ready_with_it_and_before_the_next_blocking_wait(
    context: Context,
) -> None:
    node = LeanNode("deferring", context=context)
    executor = LeanExecutor(context=context)
    seen: list[str] = []

    def first(_message: Int32) -> None:
        seen.append("first")
        executor.defer(lambda: seen.append("deferred"))

    node.create_subscription(Int32, "first", first, 10)
    node.create_subscription(Int32, "second", lambda _m: seen.append("second"), 10)
    publishers = [node.create_publisher(Int32, name, 10) for name in ("first", "second")]
    executor.add_node(node)
    wait_for(lambda: all(p.get_subscription_count() == 1 for p in publishers))
    _spin_one_wait_after(executor, publishers)
    assert seen == ["first", "second"]  # the deferred work waits for a wait that finds nothing ready
    executor.spin_once(timeout_sec=0.01)
    assert seen == ["first", "second", "deferred"]
    executor.shutdown()
    node.destroy_node()


def test_deferred_work_runs_by_its_limit_while_messages_keep_coming(context: Context) -> None:
    node = LeanNode("starving", context=context)
    executor = LeanExecutor(context=context)
    handed, ran, handled = [], [], [0]
    publisher = node.create_publisher(Int32, "stream", 10)

    def keep_busy(message: Int32) -> None:  # every message brings two: each wait finds some ready
        handled[0] += 1
        if not handed:
            handed.append(time.monotonic())
            executor.defer(lambda: ran.append(time.monotonic()))
        if not ran:
            publisher.publish(Int32(data=message.data + 1))
            publisher.publish(Int32(data=message.data + 2))

    node.create_subscription(Int32, "stream", keep_busy, 10)
    executor.add_node(node)
    wait_for(lambda: publisher.get_subscription_count() == 1)
    publisher.publish(Int32(data=0))
    for _ in range(100_000):
        executor.spin_once(timeout_sec=1.0)
        if ran:
            break
    assert ran, "the deferred work never ran while messages kept coming"
    assert ran[0] - handed[0] >= DEFERRAL_LIMIT  # it waited behind the stream, then ran regardless
    assert handled[0] > 1
    executor.shutdown()
    node.destroy_node()
