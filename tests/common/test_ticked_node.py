"""iauv_common.ros.ticked_node in lockstep: a tick waits for its sensor samples, gives up on one lost
on its way after sensor_patience (and says so), gives up on the perception of a frame whose image never
reached the pose estimator after frame_patience, and never gives up on the stack's own inputs."""

from __future__ import annotations

import time

import pytest
from geometry_msgs.msg import WrenchStamped
from iauv_common import contract
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.conversions import to_stamp
from iauv_common.ros.qos import RELIABLE, SENSOR
from iauv_common.ros.ticked_node import Tick, TickedNode
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, JointState

from tests.support.ros_harness import Harness, harness, wait_for

pytestmark = pytest.mark.process
PATIENCE = package_defaults("iauv_common", "stack_node")["sensor_patience"]  # [s, wall]
FRAME_PATIENCE = package_defaults("iauv_common", "stack_node")["frame_patience"]  # [s, wall]


class Probe(TickedNode):
    """Answers ticks with nothing but a note of their stamps; waits for the fingertip forces."""

    def __init__(self, odometry: bool, **node_options: object) -> None:
        super().__init__("probe", wrenches=True, **node_options)
        self.answers: list[int] = []
        self.start_ticking(odometry_topic=contract.NAVIGATION_ODOM_LOCAL if odometry else None)

    def answer(self, tick: Tick) -> None:
        self.answers.append(tick.stamp)


class Watcher(TickedNode):
    """Answers ticks once the perception of every frame announced before them is in."""

    def __init__(self, **node_options: object) -> None:
        super().__init__("watcher", perception=True, **node_options)
        self.answers: list[int] = []
        self.start_ticking()

    def answer(self, tick: Tick) -> None:
        self.answers.append(tick.stamp)


class World(Node):
    """Publishes a tick's fingertip forces (of the fingers asked for), its joint_states and odometry."""

    def __init__(self, **node_options: object) -> None:
        super().__init__("world", **node_options)
        topics = {f: contract.wrench_topic(f) for f in contract.FINGERS}
        self.wrench = {f: self.create_publisher(WrenchStamped, topic, SENSOR) for f, topic in topics.items()}
        self.joints = self.create_publisher(JointState, contract.JOINT_STATES, SENSOR)
        self.odometry = self.create_publisher(Odometry, contract.NAVIGATION_ODOM_LOCAL, RELIABLE)
        self.camera = self.create_publisher(CameraInfo, contract.CAMERA_INFO, SENSOR)

    def tick(self, stamp: int, fingers: tuple[str, ...]) -> None:
        for finger in fingers:
            message = WrenchStamped()
            message.header.stamp = to_stamp(stamp)
            self.wrench[finger].publish(message)
        message = JointState()
        message.header.stamp = to_stamp(stamp)
        self.joints.publish(message)

    def frame(self, stamp: int) -> None:
        """A camera frame announced (its camera_info) whose image the pose estimator never gets."""
        message = CameraInfo()
        message.header.stamp = to_stamp(stamp)
        self.camera.publish(message)

    def estimate(self, stamp: int) -> None:
        message = Odometry()
        message.header.stamp = to_stamp(stamp)
        self.odometry.publish(message)


def start(h: Harness, odometry: bool) -> tuple[Probe, World]:
    options = {"context": h.context, "namespace": "iauv"}
    probe, world = h.add(Probe(odometry, **options)), h.add(World(**options))
    assert wait_for(lambda: all(p.get_subscription_count() > 0 for p in (*world.wrench.values(), world.joints)))
    time.sleep(0.5)  # the writers' side of the matching
    return probe, world


def test_a_tick_with_all_its_sensor_samples_is_answered_at_once() -> None:
    with harness() as h:
        probe, world = start(h, odometry=False)
        world.tick(0, contract.FINGERS)
        assert wait_for(lambda: probe.answers == [0])
        assert probe.sensor_gaps == 0


def test_a_sensor_sample_lost_on_its_way_is_given_up_on_after_the_patience_and_counted() -> None:
    with harness() as h:
        probe, world = start(h, odometry=False)
        published = time.monotonic()
        world.tick(0, contract.FINGERS[:2])  # the third finger's sample never comes
        assert wait_for(lambda: probe.answers == [0], timeout=30.0)
        assert time.monotonic() - published >= PATIENCE  # it waited the patience first
        assert probe.sensor_gaps == 1


def test_the_stack_s_own_inputs_are_never_given_up_on() -> None:
    with harness() as h:
        probe, world = start(h, odometry=True)
        world.tick(0, contract.FINGERS)
        time.sleep(3 * PATIENCE)
        assert probe.answers == []  # no navigation estimate yet: it always comes in lockstep, so wait
        world.estimate(0)
        assert wait_for(lambda: probe.answers == [0])
        assert probe.sensor_gaps == 0


def test_a_frame_whose_perception_never_comes_is_given_up_on_after_the_frame_patience_and_counted() -> None:
    """The pose estimator stopped for 2 s lost the image sent meanwhile; no newer frame comes while the
    lockstep waits, so without the patience the stack waited until the simulator gave up on it."""
    with harness() as h:
        options = {"context": h.context, "namespace": "iauv"}
        watcher, world = h.add(Watcher(**options)), h.add(World(**options))
        assert wait_for(lambda: world.camera.get_subscription_count() > 0 and world.joints.get_subscription_count() > 0)
        time.sleep(0.5)  # the writers' side of the matching
        world.frame(0)
        world.tick(0, ())
        assert wait_for(lambda: watcher.answers == [0])  # a frame is due from the tick after it
        published = time.monotonic()
        world.tick(10_000_000, ())
        assert wait_for(lambda: watcher.answers == [0, 10_000_000], timeout=30.0)
        assert time.monotonic() - published >= FRAME_PATIENCE  # it waited the patience first
        assert watcher.frame_gaps == 1
