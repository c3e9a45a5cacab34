"""The simulator, the navigation and the controllers in one process, with a node that publishes a fixed
mission phase each tick (what the sequencer does in a mission), for tests of the controllers in the
real simulator."""

from __future__ import annotations

from typing import Any

from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from iauv_control.arm_controller_node import ArmControllerNode
from iauv_control.gripper_controller_node import GripperControllerNode
from iauv_control.ros_support import RELIABLE, SENSOR
from iauv_control.vehicle_controller_node import VehicleControllerNode
from iauv_msgs.msg import MissionPhase
from iauv_perception.grasp_planner_node import GraspPlanner
from iauv_perception.navigation_node import Navigation
from iauv_perception.pose_estimation_node import PoseEstimation
from tests.support.ros_harness import Harness

IDEAL_SIMULATOR = {
    "sensors.gps.horizontal_sigma": 0.0,
    "sensors.gps.vertical_sigma": 0.0,
    "sensors.pressure.depth_sigma": 0.0,
    "sensors.imu.orientation_sigma": 0.0,
    "sensors.imu.gyro_noise_density": 0.0,
    "sensors.imu.accel_noise_density": 0.0,
    "sensors.dvl.velocity_sigma": 0.0,
}
IDEAL_NAVIGATION = {
    "gps_sigma": 0.01,
    "depth_sigma": 0.001,
    "dvl_sigma": 1e-4,
    "orientation_sigma": 1e-5,
    "accel_noise": 1e-4,
    "gyro_noise": 1e-5,
}


class PhasePublisher(Node):
    """Answers each tick with mission/phase = `phase` (set `phase` to change it)."""

    def __init__(self, phase: int, **node_options: object) -> None:
        super().__init__("test_phase", namespace="iauv", **node_options)
        self.phase = phase
        self.publisher = self.create_publisher(MissionPhase, "mission/phase", RELIABLE)
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    def on_tick(self, message: JointState) -> None:
        self.publisher.publish(MissionPhase(header=message.header, phase=self.phase))


def overrides(values: dict[str, Any]) -> list[Parameter]:
    return [Parameter(name, value=value) for name, value in values.items()]


def start_stack(
    h: Harness,
    phase: int,
    simulator: dict[str, Any] | None = None,
    ideal: bool = True,
    vehicle: dict[str, Any] | None = None,
    arm: dict[str, Any] | None = None,
    navigation_remaps: dict[str, str] | None = None,
) -> dict[str, Node]:
    """Simulator (lockstep), navigation, pose estimation, grasp planner, the three controllers and a phase
    publisher. `navigation_remaps` renames the navigation node's topics (FROM: TO)."""
    nodes: dict[str, Node] = {}
    nodes["simulator"] = h.simulator(**({**IDEAL_SIMULATOR} if ideal else {}), **(simulator or {}))
    context = h.context
    remaps = [item for source, target in (navigation_remaps or {}).items() for item in ("-r", f"{source}:={target}")]
    nodes["navigation"] = h.add(
        Navigation(
            context=context,
            parameter_overrides=overrides(IDEAL_NAVIGATION if ideal else {}),
            cli_args=["--ros-args", *remaps] if remaps else None,
        )
    )
    nodes["grasp_planner"] = h.add(GraspPlanner(context=context))
    nodes["pose_estimation"] = h.add(PoseEstimation(context=context))
    nodes["vehicle"] = h.add(VehicleControllerNode(context=context, parameter_overrides=overrides(vehicle or {})))
    nodes["arm"] = h.add(ArmControllerNode(context=context, parameter_overrides=overrides(arm or {})))
    nodes["gripper"] = h.add(GripperControllerNode(context=context))
    nodes["phase"] = h.add(PhasePublisher(phase, context=context))
    return nodes
