"""`scripts/iauv record`: record topics into a rosbag2 MCAP bag (bags.writer).

The recorder subscribes to each topic with a QoS that matches every publisher (reliable only if all
of them are, transient local if any is), picks up topics that appear later (the graph is polled twice
a second on the steady clock, so that the first half second of sim time is not lost waiting for a
/clock), and writes the serialized messages as received (nothing is deserialised), stamped with its
ROS clock (the sim time of /clock with --use-sim-time). The messages never reach Python: the data path
(iauv_common.ros._serialized_recording.ChunkRecorder) takes them on its own thread, in C++ on rcl, and
lays them out in MCAP chunks; this node writes the finished chunks (every WRITE_PERIOD_S or
--chunk-seconds, the shorter), and at least every --chunk-seconds cuts the chunk in progress, writes
it and rewrites metadata.yaml. SIGINT and SIGTERM close the bag properly; a full disk (or a quota, or
a file size limit) ends the recording with exit status 3. It runs at SCHED_BATCH (iauv_tools.scheduling),
so that the messages it is woken for do not preempt the nodes that publish them.

With --ready-namespace NS it takes part in the stack's start-up handshake (docs/interfaces.md,
"Start-up"): it publishes on NS/stack/node_ready that it is ready once it is subscribed, and matched, to
every topic the simulator's NS/simulator/info lists, so that a bag never lacks the first tick. A
simulator that publishes joint_states and no simulator/info speaks contract version 1 ("Versions"): it
knows no handshake and lists no topics, so the recorder is then ready once subscribed to its joint_states
and to what the stack's nodes say they publish (such a simulator starts on its own, after its settle time).
"""

from __future__ import annotations

import re
import sys
import time
from datetime import datetime
from pathlib import Path

import rclpy
from ament_index_python.packages import get_package_prefix
from iauv_common import contract
from iauv_common.message_definitions import known, stack_typestore
from iauv_common.ros._serialized_recording import ChunkRecorder, message_type_support
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import LATCHED, LATCHED_PER_PUBLISHER
from iauv_common.ros.spinning import spin_until_signalled
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from iauv_msgs.msg import Readiness, SimulatorInfo
from iauv_tools.bags.mcap_file import BuiltChunk
from iauv_tools.bags.writer import BagWriter, NoRoomError, QosDict
from iauv_tools.cli import build_parser
from iauv_tools.scheduling import run_as_batch

SKIP = set(contract.ROS_HOUSEKEEPING)  # as ros2 bag record leaves them out
DISK_FULL = 3  # exit status
# [s] how often finished chunks are written: at 37 MB/s (`scripts/iauv bench bags`) 4 chunks wait at most.
WRITE_PERIOD_S = 0.1


def offered_qos(node: LeanNode, topic: str) -> tuple[QoSProfile, list[QosDict]]:
    """A subscription QoS compatible with every publisher of `topic`, and the offered profiles (v9 form)."""
    publishers = node.get_publishers_info_by_topic(topic)
    reliable = bool(publishers) and all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = any(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
    profile = QoSProfile(
        depth=1000,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )
    offered = [
        {
            "history": p.qos_profile.history.name.lower(),
            "depth": int(p.qos_profile.depth),
            "reliability": p.qos_profile.reliability.name.lower(),
            "durability": p.qos_profile.durability.name.lower(),
            "deadline": qos_duration(p.qos_profile.deadline),
            "lifespan": qos_duration(p.qos_profile.lifespan),
            "liveliness": p.qos_profile.liveliness.name.lower(),
            "liveliness_lease_duration": qos_duration(p.qos_profile.liveliness_lease_duration),
            "avoid_ros_namespace_conventions": False,
        }
        for p in publishers
    ]
    return profile, offered


def qos_duration(duration: Duration) -> dict[str, int]:
    """A duration the graph reports for a publisher, as rosbag2 v9 writes it (an infinite one, as the
    rmw gives it, is 9223372036 s 854775807 ns)."""
    sec, nsec = divmod(duration.nanoseconds, 10**9)
    return {"sec": sec, "nsec": nsec}


def type_support_library(package: str) -> Path:
    """The rosidl_typesupport_c library of a message package, found in the ament index as rosbag2 finds it."""
    return Path(get_package_prefix(package)) / "lib" / f"lib{package}__rosidl_typesupport_c.so"


def type_support(msgtype: str) -> object:
    """The C type support (a capsule) of a ROS type name such as sensor_msgs/msg/Image, from its
    package's library, without importing its Python message class."""
    return message_type_support(str(type_support_library(msgtype.split("/")[0])), msgtype)


class Recorder(LeanNode):
    def __init__(
        self,
        output: Path,
        topics: list[str],
        record_all: bool,
        exclude: str | None,
        chunk_seconds: float,
        ready_namespace: str | None = None,
        use_sim_time: bool = False,
    ) -> None:
        super().__init__("recorder", namespace="iauv_tools")
        self.bag = BagWriter(output)
        # The message definitions, built now (0.1 s of CPU), not when the first topic appears: that
        # topic's subscription is then made as soon as it is discovered.
        stack_typestore()
        self.topics = set(topics)
        self.record_all = record_all
        self.exclude = re.compile(exclude) if exclude else None
        self.chunk_seconds = chunk_seconds
        self.channels: dict[str, int] = {}
        self.unknown: set[str] = set()
        self.data_path = ChunkRecorder(
            self.context.handle.pointer,
            self.handle.pointer,
            self.bag.chunk_size,
            clock_type_support=type_support("rosgraph_msgs/msg/Clock") if use_sim_time else None,
        )
        self.last_flush = time.monotonic()
        self.closed = False
        self.disk_full = False
        self.ready_namespace = ready_namespace.rstrip("/") if ready_namespace else None
        self.simulator: SimulatorInfo | None = None
        self.ready_pub = None
        self.declared: tuple[bool, tuple[str, ...]] | None = None
        self.announced: set[str] = set()  # topics the stack's nodes say they publish (stack/node_ready)
        if self.ready_namespace is not None:
            self.ready_pub = self.create_publisher(Readiness, f"{self.ready_namespace}/{contract.NODE_READY}", LATCHED)
            self.create_subscription(
                SimulatorInfo, f"{self.ready_namespace}/{contract.SIMULATOR_INFO}", self.on_simulator, LATCHED
            )
            self.create_subscription(
                Readiness, f"{self.ready_namespace}/{contract.NODE_READY}", self.on_node_ready, LATCHED_PER_PUBLISHER
            )
        self.discover()
        # Steady-clock polling: on sim time the timer would not fire before the first /clock, and the
        # first half second of the simulation would be lost.
        self.create_timer(0.5, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.create_timer(0.05, self.poll_readiness, clock=Clock(clock_type=ClockType.STEADY_TIME))
        write_period = min(WRITE_PERIOD_S, chunk_seconds)
        self.create_timer(write_period, self.write_chunks, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def wanted(self, topic: str) -> bool:
        if topic in SKIP or (self.exclude and self.exclude.search(topic)):
            return False
        return self.record_all or topic in self.topics

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.channels or topic in self.unknown or not self.wanted(topic):
                continue
            msgtype = types[0]
            if not known(msgtype):
                self.unknown.add(topic)
                self.get_logger().warning(f"{topic}: unknown message type {msgtype}, not recorded")
                continue
            profile, offered = offered_qos(self, topic)
            if not offered:
                continue
            if self.closed:
                return
            try:
                self.channels[topic] = self.bag.add_topic(topic, msgtype, offered)
            except NoRoomError as error:
                self.no_room(error)
                return
            self.data_path.subscribe(
                self.channels[topic],
                topic,
                type_support(msgtype),
                reliable=profile.reliability == ReliabilityPolicy.RELIABLE,
                transient_local=profile.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                depth=profile.depth,
            )

    # -- the handshake -------------------------------------------------------------------------------
    def on_simulator(self, info: SimulatorInfo) -> None:
        self.simulator = info
        self.discover()

    def on_node_ready(self, message: Readiness) -> None:
        fresh = set(message.published_topics) - self.announced
        if fresh:
            self.announced |= fresh
            self.discover()

    def waiting_for(self) -> list[str]:
        """The topics of the simulator and of the stack's nodes that are not subscribed yet (with a publisher)."""
        joint_states = f"{self.ready_namespace}/{contract.JOINT_STATES}"
        if self.simulator is not None:
            expected = set(self.simulator.published_topics)
        elif self.count_publishers(f"{self.ready_namespace}/{contract.SIMULATOR_INFO}") or not self.count_publishers(
            joint_states
        ):
            return [f"{self.ready_namespace}/{contract.SIMULATOR_INFO}"]
        else:  # a contract v1 simulator
            expected = {joint_states}
        return [
            topic
            for topic in sorted(expected | self.announced)
            if self.wanted(topic)
            and topic not in self.unknown
            and (topic not in self.channels or not self.data_path.publisher_count(self.channels[topic]))
        ]

    def poll_readiness(self) -> None:
        if self.ready_pub is None:
            return
        missing = self.waiting_for()
        if missing and len(missing) < 10:
            self.discover()
            missing = self.waiting_for()
        ready = not missing
        recorded = tuple(sorted(self.channels))
        if (ready, recorded) == self.declared:
            return
        self.declared = (ready, recorded)
        detail = (
            "" if ready else f"not subscribed yet to {', '.join(missing[:5])}" + (" ..." if len(missing) > 5 else "")
        )
        message = Readiness(node=self.get_fully_qualified_name(), ready=ready, detail=detail)
        message.recorded_topics = list(recorded)
        message.contract_version = contract.CONTRACT_VERSION
        self.ready_pub.publish(message)

    # -- writing -------------------------------------------------------------------------------------
    def write_chunks(self) -> None:
        """Write the chunks the data path has finished; every --chunk-seconds also the chunk in
        progress, and rewrite metadata.yaml."""
        if self.closed:
            return
        flush = time.monotonic() - self.last_flush >= self.chunk_seconds
        if flush:
            self.data_path.cut()
        try:
            self.write_taken()
            if flush:
                self.bag.flush()
                self.last_flush = time.monotonic()
        except NoRoomError as error:
            self.no_room(error)

    def write_taken(self) -> None:
        """Write the chunks the data path has finished."""
        for chunk in self.data_path.take_chunks():
            self.bag.add_chunk(BuiltChunk.taken(chunk))

    @property
    def counts(self) -> dict[str, int]:
        return {topic: self.bag.counts[channel] for topic, channel in self.channels.items()}

    def close(self) -> None:
        """Stop taking messages, write every one taken, and end the bag."""
        self.data_path.stop()
        if self.closed:
            return
        self.data_path.cut()
        self.closed = True
        try:
            self.write_taken()
            self.bag.close()
        except NoRoomError as error:
            self.no_room(error)

    def no_room(self, error: NoRoomError) -> None:
        self.disk_full = True
        self.closed = True
        self.get_logger().fatal(
            f"{error.strerror}: the recording stops; {self.bag.path} keeps what was flushed until then"
        )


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
    if problem := run_as_batch():  # before rclpy starts any thread: every thread of the recorder inherits it
        print(f"scripts/iauv record: {problem}", file=sys.stderr)
    rclpy.init(args=[])  # the arguments are ours (argparse): none is for rcl
    recorder = Recorder(
        output,
        arguments.topics,
        arguments.all,
        arguments.exclude,
        arguments.chunk_seconds,
        arguments.ready_namespace,
        use_sim_time=bool(arguments.use_sim_time),
    )
    executor = LeanExecutor()
    executor.add_node(recorder)
    deadline = time.monotonic() + arguments.duration if arguments.duration else None
    try:
        spin_until_signalled(
            executor, lambda: not recorder.disk_full and (deadline is None or time.monotonic() < deadline)
        )
    finally:
        recorder.close()
        total = sum(recorder.counts.values())
        print(f"recorded {total} messages on {len(recorder.counts)} topics into {output}", file=sys.stderr)
        recorder.destroy_node()
        rclpy.try_shutdown()
    return DISK_FULL if recorder.disk_full else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
