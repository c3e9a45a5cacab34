"""The sequencer node (iauv_mission.sequencer_node) in one process with a stand-in for the simulator
and the navigation: the start-up handshake it leads, its settings taken from the mission's merged
parameters (issue 12's bug: the grip test ignored the configured force setpoint), the abort that needs
no tick, and a simulator restart."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from iauv_common import contract
from iauv_common.contract import Phase
from iauv_common.parameter_files import merge
from iauv_common.ros.conversions import odometry
from iauv_common.ros.qos import LATCHED, RELIABLE, SENSOR
from iauv_mission.sequencer_node import Sequencer
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from iauv_msgs.msg import MissionPhase, Readiness
from iauv_perception.grasp_planner_node import GraspPlanner
from iauv_sim.description.urdf_builder import build_robot_description
from iauv_tools.launch.mission_config import parameter_file
from tests.support import configuration
from tests.support.ros_harness import Harness, Recorder, harness, wait_for

pytestmark = pytest.mark.process
PARTICIPANTS = ["navigation", "arm_controller"]
TICK = 10_000_000


class World(Node):
    """robot_description, and on request one tick: the fingertip forces (zero), joint_states with the
    arm at rest, and the navigation's estimate of it (the vehicle at the origin); readiness on behalf of
    participants."""

    def __init__(self, **options: object) -> None:
        super().__init__("test_world", **options)
        self.description = self.create_publisher(String, contract.ROBOT_DESCRIPTION, LATCHED)
        self.description.publish(String(data=build_robot_description(configuration.robot()).urdf))
        self.joints = self.create_publisher(JointState, contract.JOINT_STATES, RELIABLE)
        self.odometry = self.create_publisher(Odometry, contract.NAVIGATION_ODOM_LOCAL, RELIABLE)
        self.abort = self.create_publisher(String, contract.MISSION_ABORT, RELIABLE)
        self.wrenches = [self.create_publisher(WrenchStamped, t, SENSOR) for t in contract.WRENCH_TOPICS]
        self.ready = {name: self.create_publisher(Readiness, contract.NODE_READY, LATCHED) for name in PARTICIPANTS}
        rest = configuration.control().arm.rest + [0.9, -0.9] * 3
        self.positions = [float(v) for v in rest]

    def say_ready(self, name: str, ready: bool) -> None:
        self.ready[name].publish(Readiness(node=f"/iauv/{name}", ready=ready, detail="" if ready else "waiting"))

    def tick(self, stamp: int) -> None:
        message = JointState(name=list(contract.ACTUATED_JOINTS), position=self.positions)
        message.velocity = [0.0] * len(self.positions)
        message.effort = [0.0] * len(self.positions)
        message.header.stamp.sec, message.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
        for publisher, finger in zip(self.wrenches, contract.FINGERS, strict=True):
            wrench = WrenchStamped()
            wrench.header.stamp = message.header.stamp
            wrench.header.frame_id = contract.fingertip_frame(finger)
            publisher.publish(wrench)
        self.odometry.publish(
            odometry(
                stamp,
                contract.ODOM,
                contract.BASE_LINK,
                np.zeros(3),
                np.array([0, 0, 0, 1.0]),
                np.zeros(3),
                np.zeros(3),
            )
        )
        self.joints.publish(message)


def mission_parameters(tmp_path: Path, override: dict) -> list[str]:
    """The parameter files a mission gives the sequencer (control.yaml, sequencer.yaml), with `override`."""
    config = configuration.mission_config()
    files = []
    for name in ("control", "sequencer"):
        tree = merge(config.parameters[name], override.get(name, {}))
        if name == "sequencer":
            tree["participants"] = PARTICIPANTS
        path = tmp_path / f"{name}.yaml"
        path.write_text(parameter_file(tree))
        files += ["--params-file", str(path)]
    return files


@pytest.fixture
def stack(tmp_path: Path) -> Iterator[tuple[Harness, Sequencer, World, Recorder]]:
    # the paper's even grip, so that the grip fraction may be 0.9 (above the balance's floor)
    override = {
        "control": {"gripper": {"force_setpoint": 12.0, "balance_floor": 1.0}},
        "sequencer": {"phases": {"grip_fraction": 0.9}},
    }
    with harness() as h:
        options = {"context": h.context, "namespace": "iauv"}
        world = h.add(World(**options))
        h.add(GraspPlanner(**options))
        sequencer = h.add(Sequencer(**options, cli_args=["--ros-args", *mission_parameters(tmp_path, override)]))
        topics = {contract.STACK_READY: (Readiness, LATCHED), contract.MISSION_PHASE: (MissionPhase, RELIABLE)}
        recorder = h.add(Recorder(h.context, topics))
        yield h, sequencer, world, recorder


def test_the_settings_come_from_the_missions_parameter_files(stack: tuple) -> None:
    _, sequencer, _, _ = stack
    assert sequencer.config.gripper.force_setpoint == 12.0
    assert sequencer.machine.settings.grip_fraction == 0.9


def test_the_stack_is_ready_once_every_participant_and_the_sequencer_are(stack: tuple) -> None:
    _, sequencer, world, recorder = stack
    assert wait_for(lambda: recorder.get(contract.STACK_READY))
    first = recorder.get(contract.STACK_READY)[-1]
    assert not first.ready and "/iauv/navigation (not started)" in first.detail
    world.say_ready("navigation", True)
    world.say_ready("arm_controller", False)
    assert wait_for(lambda: "/iauv/arm_controller: waiting" in recorder.get(contract.STACK_READY)[-1].detail)
    assert not recorder.get(contract.STACK_READY)[-1].ready
    world.say_ready("arm_controller", True)
    assert wait_for(lambda: recorder.get(contract.STACK_READY)[-1].ready), recorder.get(contract.STACK_READY)[-1]


def test_a_reader_of_the_phases_the_publisher_cannot_serve_does_not_hold_the_stack_back(stack: tuple) -> None:
    """The sequencer waits until its phase publisher has matched every reader it can serve (the mission's
    monitor once lost NAVIGATION and TRACKING); one asking for transient local never matches the volatile
    publisher, and a user's reader of that kind must not keep the mission from starting."""
    h, sequencer, world, recorder = stack
    reader = h.add(Node("transient_local_reader", namespace="iauv", context=h.context))
    never = reader.create_subscription(MissionPhase, contract.MISSION_PHASE, lambda _: None, LATCHED)
    readers = sequencer.get_subscriptions_info_by_topic
    assert wait_for(lambda: "transient_local_reader" in [r.node_name for r in readers(sequencer.phase_pub.topic_name)])
    for name in PARTICIPANTS:
        world.say_ready(name, True)
    assert wait_for(lambda: stack_said_ready(recorder)), recorder.get(contract.STACK_READY)[-1:]
    assert never.get_publisher_count() == 0


def stack_said_ready(recorder: Recorder) -> bool:
    """Whether the latest stack/ready the recorder got says ready (False before it got any)."""
    said = recorder.get(contract.STACK_READY)
    return bool(said) and said[-1].ready


def ready_and_ticking(sequencer: Sequencer, world: World, recorder: Recorder, ticks: int) -> None:
    for name in PARTICIPANTS:
        world.say_ready(name, True)
    assert wait_for(lambda: sequencer.stack_is_ready)
    for k in range(ticks):
        world.tick(k * TICK)
        assert wait_for(lambda k=k: sequencer.sync.answered == k * TICK), f"tick {k} not answered"


def test_the_mission_starts_at_the_first_tick_once_the_stack_is_ready_and_each_tick_gets_a_phase(stack: tuple) -> None:
    _, sequencer, world, recorder = stack
    ready_and_ticking(sequencer, world, recorder, 5)
    assert wait_for(lambda: len(recorder.get(contract.MISSION_PHASE)) == 5)
    phases = recorder.get(contract.MISSION_PHASE)
    assert [p.phase for p in phases] == [Phase.NAVIGATION] * 5
    assert [p.header.stamp.nanosec for p in phases] == [k * TICK for k in range(5)]


def test_an_abort_is_published_at_once_without_a_tick(stack: tuple) -> None:
    _, sequencer, world, recorder = stack
    ready_and_ticking(sequencer, world, recorder, 3)
    world.abort.publish(String(data="navigation exited with code 1"))
    assert wait_for(lambda: recorder.get(contract.MISSION_PHASE)[-1].phase == Phase.ABORTED)
    assert recorder.get(contract.MISSION_PHASE)[-1].reason == "navigation exited with code 1"


def test_a_simulator_that_starts_its_time_again_starts_the_mission_over(stack: tuple) -> None:
    _, sequencer, world, recorder = stack
    ready_and_ticking(sequencer, world, recorder, 20)
    world.abort.publish(String(data="operator"))
    assert wait_for(lambda: sequencer.machine.phase == Phase.ABORTED)
    world.tick(0)  # a new simulator: time is back at 0
    assert wait_for(lambda: sequencer.restarts == 1)
    assert wait_for(lambda: sequencer.sync.answered == 0)
    assert sequencer.machine.phase == Phase.NAVIGATION
    assert sequencer.machine.history[0][1] == Phase.NAVIGATION and len(sequencer.machine.history) == 1
