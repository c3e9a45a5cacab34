"""A publisher with a known output, for recorder and replay tests: the simulator's kinds of traffic
(camera images 640x480 rgb8 at 10 Hz and IMU at 100 Hz with the sensor-data QoS, joint states at
100 Hz and our MissionPhase at 10 Hz reliable, a latched robot_description, /clock at 100 Hz), on its
own sim time running `--speed` times faster than the wall clock.

Every message's header stamp is the sim time it was published at, so a reader can tell which ones are
missing. It waits until each topic has a subscriber before it starts (the recorder polls the graph
twice a second), and prints the number published per topic as JSON on stdout when it ends. With
--progress FILE it keeps the current sim time in FILE; with --wall-time FILE it writes there the wall
time [s] from its first tick published to its last.

    python -m tests.support.bag_source --duration 60 --speed 2
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, Imu, JointState
from std_msgs.msg import String

from iauv_msgs.msg import MissionPhase

TICK = 0.01  # [s] sim time between ticks: the 100 Hz topics publish every tick, the 10 Hz every tenth
WIDTH, HEIGHT = 640, 480
RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# as the stack's command publishers offer (iauv_common.ros.qos.COMMAND): a lease the bag must keep
LEASED = QoSProfile(
    depth=100,
    reliability=ReliabilityPolicy.RELIABLE,
    liveliness=LivelinessPolicy.AUTOMATIC,
    liveliness_lease_duration=Duration(seconds=2),
)
TOPICS = {  # topic: (type, QoS, period in ticks)
    "/src/camera/image_raw": (Image, qos_profile_sensor_data, 10),
    "/src/imu/data": (Imu, qos_profile_sensor_data, 1),
    "/src/joint_states": (JointState, RELIABLE, 1),
    "/src/mission/phase": (MissionPhase, LEASED, 10),
}


def stamp_of(tick: int) -> Time:
    nanoseconds = tick * round(TICK * 1e9)
    return Time(sec=nanoseconds // 10**9, nanosec=nanoseconds % 10**9)


def tick_of(stamp_ns: int) -> int:
    """The tick a recorded header stamp (ns) belongs to."""
    return round(stamp_ns / (TICK * 1e9))


class BagSource(Node):
    def __init__(self) -> None:
        super().__init__("bag_source")
        self.clock_pub = self.create_publisher(Clock, "/clock", RELIABLE)
        self.description_pub = self.create_publisher(String, "/src/robot_description", LATCHED)
        self.pubs = {topic: self.create_publisher(cls, topic, qos) for topic, (cls, qos, _) in TOPICS.items()}
        self.counts = {topic: 0 for topic in [*TOPICS, "/clock", "/src/robot_description"]}
        pixels = np.random.default_rng(0).integers(0, 255, (HEIGHT, WIDTH, 3), dtype=np.uint8)
        self.image = Image(height=HEIGHT, width=WIDTH, encoding="rgb8", step=3 * WIDTH, data=pixels.tobytes())
        self.joints = JointState(name=[f"arm_joint_{k}" for k in range(1, 8)], position=[0.1] * 7)

    def wait_for_subscribers(self, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        publishers = [self.clock_pub, self.description_pub, *self.pubs.values()]
        while time.monotonic() < deadline:
            if all(p.get_subscription_count() > 0 for p in publishers):
                return True
            time.sleep(0.05)
        return False

    def publish_tick(self, tick: int) -> None:
        stamp = stamp_of(tick)
        self.clock_pub.publish(Clock(clock=stamp))
        self.counts["/clock"] += 1
        for topic, (cls, _, period) in TOPICS.items():
            if tick % period:
                continue
            if cls is Image:
                message = self.image
                message.header.stamp = stamp
            elif cls is JointState:
                message = self.joints
                message.header.stamp = stamp
            elif cls is MissionPhase:
                message = MissionPhase(phase=MissionPhase.NAVIGATION, reason="cruise")
                message.header.stamp = stamp
            else:
                message = cls()
                message.header.stamp = stamp
            self.pubs[topic].publish(message)
            self.counts[topic] += 1


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="sim seconds to publish")
    parser.add_argument("--speed", type=float, default=1.0, help="sim seconds per wall second")
    parser.add_argument("--progress", type=Path, default=None, help="file holding the current sim time")
    parser.add_argument("--wall-time", type=Path, default=None, help="file to write the publishing wall time to")
    arguments = parser.parse_args(argv)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = BagSource()
    try:
        if not node.wait_for_subscribers(30.0):
            print("bag_source: no subscriber on every topic within 30 s", file=sys.stderr)
            return 1
        node.description_pub.publish(String(data="<robot name='bag_source'/>"))
        node.counts["/src/robot_description"] += 1
        start = time.monotonic()
        for tick in range(round(arguments.duration / TICK)):
            delay = start + tick * TICK / arguments.speed - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            node.publish_tick(tick)
            if arguments.progress is not None and tick % 10 == 0:
                arguments.progress.write_text(f"{tick * TICK:.2f}")
        if arguments.wall_time is not None:
            arguments.wall_time.write_text(repr(time.monotonic() - start))
        time.sleep(1.0)  # let reliable samples still in flight be acknowledged
    finally:
        print(json.dumps(node.counts))
        sys.stdout.flush()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
