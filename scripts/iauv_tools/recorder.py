"""`scripts/iauv record`: record topics into a rosbag2 MCAP bag.

The recorder subscribes to each topic with the QoS its publishers offer (reliable only if every
publisher is, transient local if any is, so that it matches them all), picks up topics that appear
later (the graph is polled twice a second), and writes the serialized messages as received (raw
subscriptions: nothing is deserialised). Crash safety: a chunk is closed and flushed at least every
--chunk-seconds, and metadata.yaml is rewritten then too, so that after SIGKILL everything before the
last closed chunk is readable (`scripts/iauv bag info` rebuilds the summary a killed recorder could not
write); SIGINT and SIGTERM close the bag properly.
"""

from __future__ import annotations

import importlib
import re
import signal
import sys
import time
from datetime import datetime
from io import StringIO
from pathlib import Path

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.interfaces import Connection, Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.metadata import dump_qos_v9
from ruamel.yaml import YAML

from iauv_tools.bag_format import stack_typestore
from iauv_tools.cli import build_parser

SKIP = {"/rosout", "/parameter_events"}  # ROS housekeeping, as ros2 bag record leaves them out


def offered_qos(node: Node, topic: str) -> tuple[QoSProfile, list[Qos]]:
    """A subscription QoS compatible with every publisher of `topic`, and the offered profiles."""
    publishers = node.get_publishers_info_by_topic(topic)
    reliable = bool(publishers) and all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = any(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
    profile = QoSProfile(
        depth=1000,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )
    offered = []
    for p in publishers:
        q = p.qos_profile
        offered.append(
            Qos(
                history=QosHistory(int(q.history)),
                depth=int(q.depth),
                reliability=QosReliability(int(q.reliability)),
                durability=QosDurability(int(q.durability)),
                deadline=QosTime(0, 0),
                lifespan=QosTime(0, 0),
                liveliness=QosLiveliness(int(q.liveliness)),
                liveliness_lease_duration=QosTime(0, 0),
                avoid_ros_namespace_conventions=False,
            )
        )
    return profile, offered


class Recorder(Node):
    def __init__(
        self, output: Path, topics: list[str], record_all: bool, exclude: str | None, chunk_seconds: float
    ) -> None:
        super().__init__("recorder", namespace="iauv_tools")
        self.typestore = stack_typestore()
        self.writer = Writer(output, version=9, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.topics = set(topics)
        self.record_all = record_all
        self.exclude = re.compile(exclude) if exclude else None
        self.chunk_seconds = chunk_seconds
        self.connections: dict[str, Connection] = {}
        self.subscriptions_by_topic: dict[str, object] = {}
        self.unknown: set[str] = set()
        self.counts: dict[str, int] = {}
        self.last_flush = time.monotonic()
        self.closed = False
        self.discover()
        # Wall-clock polling: on sim time the timer would not fire before the first /clock, and the
        # first half second of the simulation would be lost.
        self.create_timer(0.5, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def wanted(self, topic: str) -> bool:
        if topic in SKIP or (self.exclude and self.exclude.search(topic)):
            return False
        return self.record_all or topic in self.topics

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.connections or topic in self.unknown or not self.wanted(topic):
                continue
            msgtype = types[0]
            if msgtype not in self.typestore.fielddefs:
                self.unknown.add(topic)
                self.get_logger().warning(f"{topic}: unknown message type {msgtype}, not recorded")
                continue
            profile, offered = offered_qos(self, topic)
            if not offered:
                continue
            self.connections[topic] = self.writer.add_connection(
                topic, msgtype, typestore=self.typestore, serialization_format="cdr", offered_qos_profiles=offered
            )
            self.counts[topic] = 0
            self.subscriptions_by_topic[topic] = self.create_subscription(
                message_class(msgtype), topic, lambda data, t=topic: self.store(t, data), profile, raw=True
            )

    def store(self, topic: str, data: bytes) -> None:
        if self.closed:
            return
        self.writer.write(self.connections[topic], self.get_clock().now().nanoseconds, data)
        self.counts[topic] += 1
        if time.monotonic() - self.last_flush >= self.chunk_seconds:
            self.flush()

    def flush(self) -> None:
        """Close the pending chunk, flush it to the file, and rewrite metadata.yaml."""
        storage = self.writer.storage
        if storage.chunk.bio.tell():
            storage.close_chunk()
        storage.bio.flush()
        self.write_provisional_metadata()
        self.last_flush = time.monotonic()

    def write_provisional_metadata(self) -> None:
        """metadata.yaml as it would be at close, so that a killed recording still opens."""
        path = self.writer.path / "metadata.yaml"
        tmp = path.with_suffix(".yaml.partial")
        tmp.write_text(metadata_text(self.writer))
        tmp.replace(path)

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.writer.close()


def metadata_text(writer: Writer) -> str:
    """The metadata.yaml that rosbags' Writer.close() writes (which builds it inline), from the counts and
    time span the Writer keeps while recording."""
    count = sum(writer.counts.values())
    start = writer.min_timestamp if count else 0
    duration = max(0, writer.max_timestamp - writer.min_timestamp) if count else 0
    name = writer.storage.path.name
    info = {
        "version": writer.version,
        "storage_identifier": "mcap",
        "relative_file_paths": [name],
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": c.topic,
                    "type": c.msgtype,
                    "serialization_format": c.ext.serialization_format,
                    "offered_qos_profiles": dump_qos_v9(c.ext.offered_qos_profiles),
                    "type_description_hash": c.digest,
                },
                "message_count": writer.counts[c.id],
            }
            for c in writer.connections
        ],
        "compression_format": "",
        "compression_mode": "",
        "files": [
            {
                "path": name,
                "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": duration},
                "message_count": count,
            }
        ],
        "custom_data": None,
        "ros_distro": "rosbags",
    }
    stream = StringIO()
    yaml = YAML(typ="safe")
    yaml.default_flow_style = False
    yaml.dump({"rosbag2_bagfile_information": info}, stream)
    return stream.getvalue()


def message_class(msgtype: str) -> type:
    """The Python class of a ROS type name such as sensor_msgs/msg/Image."""
    package, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def default_output() -> Path:
    return Path(f"bag-{datetime.now().strftime('%Y%m%d-%H%M%S')}")


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["record", *argv])
    if not arguments.topics and not arguments.all:
        print("scripts/iauv record: name topics to record, or --all", file=sys.stderr)
        return 2
    output = Path(arguments.output) if arguments.output else default_output()
    if output.exists():
        print(f"scripts/iauv record: {output} exists already; not overwriting", file=sys.stderr)
        return 2
    rclpy.init()
    recorder = Recorder(output, arguments.topics, arguments.all, arguments.exclude, arguments.chunk_seconds)
    recorder.set_parameters([rclpy.parameter.Parameter("use_sim_time", value=bool(arguments.use_sim_time))])
    executor = SingleThreadedExecutor()
    executor.add_node(recorder)
    stop = {"requested": False}

    def request_stop(*_: object) -> None:
        stop["requested"] = True

    signal.signal(signal.SIGTERM, request_stop)
    signal.signal(signal.SIGINT, request_stop)
    deadline = time.monotonic() + arguments.duration if arguments.duration else None
    try:
        while not stop["requested"] and (deadline is None or time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        pass
    finally:
        recorder.close()
        total = sum(recorder.counts.values())
        print(f"recorded {total} messages on {len(recorder.counts)} topics into {output}", file=sys.stderr)
        recorder.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
