"""`scripts/iauv replay DIR`: publish a bag's messages with their recorded timing.

Messages go out as recorded (serialized bytes, never deserialised) at wall instants
start + (log_time - first_log_time) / rate, in the bag's order. Each topic is published with the first
QoS profile its recording offered (reliability, durability, depth), so latched topics such as
robot_description stay latched. With --clock, rosgraph_msgs/Clock carrying each message's log time is
published just before the message whenever that time advances (the bag's own /clock is then dropped),
so that nodes on sim time run on the bag's time. Unknown message types are reported once and skipped.
With --wait-for-subscribers it starts only once every replayed topic has a matched subscription
(a recorder, a node under test), so that a slow subscriber misses nothing. At the end it prints how far
the publications lagged their schedule (p50, p99, max). It exits with status 1 when it could not replay
the whole bag (a file cut or damaged, no message at all), as `bag info` does.
"""

from __future__ import annotations

import importlib
import signal
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from iauv_common import contract
from iauv_common.ros.lean_node import LeanNode
from rclpy.duration import Duration
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock

from iauv_tools.bags.read import BagError, RecordedMessage, iter_messages, parse_offered_qos, summarise
from iauv_tools.cli import build_parser


def parse_remaps(remaps: list[str]) -> dict[str, str]:
    """FROM:=TO pairs; raises ValueError with the offending text."""
    table = {}
    for item in remaps:
        source, sep, target = item.partition(":=")
        if not sep or not source or not target:
            raise ValueError(f"--remap expects FROM:=TO, got '{item}'")
        table[source] = target
    return table


# [s] a recorded duration this long or longer is infinite (rosbag2 of Humble writes 2147483647 s 4294967295 ns,
# of Jazzy the rmw's 9223372036 s 854775807 ns)
INFINITE_SEC = 2**31 - 1


def recorded_qos(offered: str) -> QoSProfile:
    """The first offered profile of the recording (reliability, durability, depth, liveliness and its
    lease); reliable, volatile, depth 10 if none was recorded."""
    profiles = parse_offered_qos(offered)
    if not profiles:
        return QoSProfile(depth=10)
    first = profiles[0]
    reliability = (
        ReliabilityPolicy.BEST_EFFORT
        if str(first.get("reliability")).lower() in ("best_effort", "2")
        else ReliabilityPolicy.RELIABLE
    )
    durability = (
        DurabilityPolicy.TRANSIENT_LOCAL
        if str(first.get("durability")).lower() in ("transient_local", "1")
        else DurabilityPolicy.VOLATILE
    )
    depth = max(1, int(first.get("depth") or 10))
    profile = QoSProfile(depth=depth, reliability=reliability, durability=durability)
    lease = first.get("liveliness_lease_duration")
    sec, nsec = (int(lease.get("sec", 0)), int(lease.get("nsec", 0))) if isinstance(lease, dict) else (0, 0)
    if sec * 10**9 + nsec > 0 and sec < INFINITE_SEC:  # a lease was offered
        profile.liveliness_lease_duration = Duration(seconds=sec, nanoseconds=nsec)
        manual = str(first.get("liveliness")).lower() in ("manual_by_topic", "3")
        profile.liveliness = LivelinessPolicy.MANUAL_BY_TOPIC if manual else LivelinessPolicy.AUTOMATIC
    return profile


def message_class(msgtype: str) -> type:
    """The Python class of a ROS type name such as sensor_msgs/msg/Image; ValueError, ImportError or
    AttributeError for a name that is none."""
    package, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


class Replayer(LeanNode):
    """Owns one publisher per replayed topic; publishing is driven by `replay` below."""

    def __init__(self, topics: dict[str, tuple[str, str]], remaps: dict[str, str], clock: bool) -> None:
        super().__init__("replay", namespace="iauv_tools")
        self.publishers_by_topic: dict[str, Publisher] = {}
        for topic, (msgtype, offered) in sorted(topics.items()):
            try:
                cls = message_class(msgtype)
            except (ValueError, ImportError, AttributeError):
                self.get_logger().warning(f"{topic}: unknown message type '{msgtype}', skipped")
                continue
            self.publishers_by_topic[topic] = self.create_publisher(
                cls, remaps.get(topic, topic), recorded_qos(offered)
            )
        self.clock_publisher = self.create_publisher(Clock, contract.CLOCK, 10) if clock else None
        self.last_clock_ns = -1

    def without_subscribers(self) -> list[str]:
        """The replayed topics (as published) no subscription is matched to yet."""
        return sorted(p.topic_name for p in self.publishers_by_topic.values() if p.get_subscription_count() == 0)

    def publish(self, message: RecordedMessage) -> None:
        if self.clock_publisher is not None and message.log_time_ns > self.last_clock_ns:
            stamp = Time(sec=message.log_time_ns // 10**9, nanosec=message.log_time_ns % 10**9)
            self.clock_publisher.publish(Clock(clock=stamp))
            self.last_clock_ns = message.log_time_ns
        publisher = self.publishers_by_topic.get(message.topic)
        if publisher is not None:
            publisher.publish(message.data)


def wait_for_subscribers(node: Replayer, stop: dict[str, bool]) -> None:
    """Until every replayed topic has a matched subscription (or a stop is requested), saying once a
    second which topics still have none."""
    said = 0.0
    while not stop["requested"] and (waiting := node.without_subscribers()):
        if time.monotonic() - said >= 1.0:
            print(f"scripts/iauv replay: waiting for a subscriber on {', '.join(waiting)}", file=sys.stderr)
            said = time.monotonic()
        time.sleep(0.05)


def replay(
    node: Replayer, folder: Path, topics: set[str], rate: float, stop: dict[str, bool], problems: list[str]
) -> tuple[int, list[float]]:
    """One pass over the bag. Returns the number published and each publication's lag behind its
    scheduled instant (s)."""
    lags: list[float] = []
    start_wall = None
    first_ns = 0
    for message in iter_messages(folder, topics, problems):
        if stop["requested"]:
            break
        if start_wall is None:
            start_wall, first_ns = time.monotonic(), message.log_time_ns
        due = start_wall + (message.log_time_ns - first_ns) * 1e-9 / rate
        while not stop["requested"] and (wait := due - time.monotonic()) > 0:
            time.sleep(min(wait, 0.05))
        if stop["requested"]:
            break
        node.publish(message)
        lags.append(time.monotonic() - due)
    return len(lags), lags


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["replay", *argv])
    folder = Path(arguments.bag)
    try:
        remaps = parse_remaps(arguments.remap)
        summary = summarise(folder)
    except (ValueError, BagError, OSError) as error:
        print(f"scripts/iauv replay: {error}", file=sys.stderr)
        return 1
    wanted = set(arguments.topics) if arguments.topics else set(summary.topics)
    missing = wanted - set(summary.topics)
    if missing:
        print(f"scripts/iauv replay: not in the bag: {', '.join(sorted(missing))}", file=sys.stderr)
        return 1
    if arguments.clock:
        wanted.discard("/clock")
    topics = {name: (summary.topics[name].msgtype, summary.topics[name].offered_qos) for name in wanted}

    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)  # --remap FROM:=TO is ours, not rcl's
    stop = {"requested": False}

    def request_stop(*_: object) -> None:
        stop["requested"] = True

    signal.signal(signal.SIGINT, request_stop)
    signal.signal(signal.SIGTERM, request_stop)
    node = Replayer(topics, remaps, arguments.clock)
    problems: list[str] = []
    total, lags = 0, []
    try:
        if arguments.wait_for_subscribers:
            wait_for_subscribers(node, stop)
        time.sleep(max(0.0, arguments.delay))  # let subscribers discover the publishers
        while not stop["requested"]:
            count, pass_lags = replay(node, folder, set(node.publishers_by_topic), arguments.rate, stop, problems)
            total += count
            lags += pass_lags
            if not arguments.loop or count == 0:
                break
        time.sleep(0.2)  # let the last samples leave before the publishers go
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    for problem in dict.fromkeys(problems):
        print(f"scripts/iauv replay: {problem}", file=sys.stderr)
    if lags:
        ms = np.percentile(np.asarray(lags) * 1e3, [50, 99, 100])
        print(
            f"replayed {total} messages; lag behind schedule p50 {ms[0]:.2f} ms, p99 {ms[1]:.2f} ms, "
            f"max {ms[2]:.2f} ms",
            file=sys.stderr,
        )
    else:
        print("scripts/iauv replay: the bag holds no message to replay", file=sys.stderr)
    if stop["requested"]:
        return 130
    return 1 if problems or not lags else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
