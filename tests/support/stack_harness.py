"""The simulator, the navigation and the controllers in one process, with a node that publishes a fixed
mission phase each tick (what the sequencer does in a mission), for tests of the controllers in the
real simulator."""

from __future__ import annotations

from typing import Any

from iauv_common import contract
from iauv_common.parameter_files import flatten
from iauv_common.ros.qos import RELIABLE, SENSOR
from iauv_common.validation import validated
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from iauv_control.arm_controller_node import ArmControllerNode
from iauv_control.gripper_controller_node import GripperControllerNode
from iauv_control.vehicle_controller_node import VehicleControllerNode
from iauv_msgs.msg import MissionPhase
from iauv_perception.grasp_planner_node import GraspPlanner
from iauv_perception.navigation_node import Navigation
from iauv_perception.pose_estimation_node import PoseEstimation
from iauv_tools.launch.mission_config import DEFAULT_CONFIG, MissionFile, read_yaml
from tests.support.ros_harness import Harness


def ideal_sensors(section: str) -> dict[str, Any]:
    """The --sensors ideal overrides of config/mission.yaml for the simulator or the navigation, as the
    dotted parameter names of a node."""
    mission = validated(MissionFile, read_yaml(DEFAULT_CONFIG, "config"))
    return flatten(getattr(mission.ideal_sensors, section) or {})


class PhasePublisher(Node):
    """Answers each tick with mission/phase = `phase`, begun at t = 0 (set `phase` to change it)."""

    def __init__(self, phase: int, **node_options: object) -> None:
        super().__init__("test_phase", **node_options)
        self.phase = phase
        self.publisher = self.create_publisher(MissionPhase, contract.MISSION_PHASE, RELIABLE)
        self.create_subscription(JointState, contract.JOINT_STATES, self.on_tick, SENSOR)

    def on_tick(self, message: JointState) -> None:
        self.publisher.publish(MissionPhase(header=message.header, phase=self.phase))


def overrides(values: dict[str, Any]) -> list[Parameter]:
    return [Parameter(name, value=value) for name, value in values.items()]


def start_stack(
    h: Harness,
    phase: int,
    simulator: dict[str, Any] | None = None,
    ideal: bool = True,
    control: dict[str, Any] | None = None,
    navigation_remaps: dict[str, str] | None = None,
) -> dict[str, Node]:
    """Simulator (lockstep), navigation, pose estimation, grasp planner, the three controllers and a phase
    publisher. `control` overrides the controllers' parameters (dotted names); `navigation_remaps`
    renames the navigation node's topics (FROM: TO)."""
    nodes: dict[str, Node] = {}
    nodes["simulator"] = h.simulator(**(ideal_sensors("simulator") if ideal else {}), **(simulator or {}))
    options = {"context": h.context, "namespace": "iauv"}
    remaps = [item for source, target in (navigation_remaps or {}).items() for item in ("-r", f"{source}:={target}")]
    nodes["navigation"] = h.add(
        Navigation(
            **options,
            parameter_overrides=overrides(ideal_sensors("navigation") if ideal else {}),
            cli_args=["--ros-args", *remaps] if remaps else None,
        )
    )
    nodes["grasp_planner"] = h.add(GraspPlanner(**options))
    nodes["pose_estimation"] = h.add(PoseEstimation(**options))
    control_overrides = overrides(control or {})
    nodes["vehicle"] = h.add(VehicleControllerNode(**options, parameter_overrides=control_overrides))
    nodes["arm"] = h.add(ArmControllerNode(**options, parameter_overrides=control_overrides))
    nodes["gripper"] = h.add(GripperControllerNode(**options, parameter_overrides=control_overrides))
    nodes["phase"] = h.add(PhasePublisher(phase, **options))
    return nodes
