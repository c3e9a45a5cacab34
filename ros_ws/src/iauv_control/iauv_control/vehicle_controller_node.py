"""Vehicle controller node: six SISO PIDs and the thruster allocation (iauv_control.vehicle_control) on
the navigation's estimate (odometry_topic), following the reference it publishes on
control/vehicle_reference: a straight path at constant depth with the paper's speed profile (5 s of
trapezoidal acceleration, then cruise, never stopping), started by the mission's navigation phase,
moved sideways while the object is tracked so that it passes the object at the arm's design distance
(iauv_control.path_offset, on the object track of iauv_control.track_observation); a safe abort ramps
the speed down and holds. With vehicle.payload_feedforward the arm's weight in water, from the tick's
joint positions and the description's <buoyancy>, is countered beside g(eta). Thrust goes out stamped
with its tick on thrusters/command_stamped (contract v2) or unstamped on thrusters/command (v1).
"""

from __future__ import annotations

import math

import numpy as np
from iauv_common import contract
from iauv_common.contract import Phase
from iauv_common.geometry import quaternion_to_matrix
from iauv_common.parameter_files import package_defaults
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import odometry, quaternion_of, to_stamp, vector_of
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import COMMAND, RELIABLE
from iauv_common.ros.spinning import run_node
from iauv_common.ros.ticked_node import Perception, PhaseState, Tick, TickedNode
from nav_msgs.msg import Odometry
from std_msgs.msg import Float64MultiArray

from iauv_control.config import ControlParameters
from iauv_control.path_offset import PathOffset
from iauv_control.track_observation import new_track, observe
from iauv_control.trajectory import SpeedProfile
from iauv_control.vehicle_control import VehicleController, VehicleState
from iauv_msgs.msg import ThrusterCommand

MOVING = (Phase.NAVIGATION, Phase.TRACKING, Phase.POSITIONING, Phase.GRASPING, Phase.LIFTING, Phase.COMPLETED)
AIMING = (Phase.TRACKING, Phase.POSITIONING)  # the path's sideways move follows the object track


def state_of(message: Odometry) -> VehicleState:
    pose, twist = message.pose.pose, message.twist.twist
    return VehicleState(
        vector_of(pose.position), quaternion_of(pose.orientation), vector_of(twist.linear), vector_of(twist.angular)
    )


class VehicleControllerNode(TickedNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("vehicle_controller", robot=True, perception=True, **node_options)
        self.config = c = node_config(self, ControlParameters, package_defaults("iauv_control", "control"))
        self.period = c.control_period
        self.controller = VehicleController(
            c.vehicle.pid_gains(), c.vehicle.restoring(), c.vehicle.thrusters.allocation()
        )
        self.profile = self.new_profile()
        self.start: np.ndarray | None = None
        self.track = new_track(c.tracking)
        self.path_offset = PathOffset(c.reference.path_offset(), self.period)
        self.thrust_pub = self.create_publisher(ThrusterCommand, contract.THRUST_COMMAND_STAMPED, COMMAND)
        self.thrust_v1_pub = self.create_publisher(Float64MultiArray, contract.THRUST_COMMAND, COMMAND)
        self.reference_pub = self.create_publisher(Odometry, contract.VEHICLE_REFERENCE, RELIABLE)
        self.start_ticking(odometry_topic=c.odometry_topic, phase=True, wait_for_phase=c.wait_for_phase)

    def new_profile(self) -> SpeedProfile:
        r = self.config.reference
        return SpeedProfile(r.cruise_speed, r.acceleration_time, r.jerk_fraction)

    def on_robot(self, robot: RobotModel) -> None:
        if self.config.vehicle.payload_feedforward and robot.buoyancy is None:
            raise ValueError(
                "vehicle.payload_feedforward needs the <buoyancy> element of robot_description"
                " (docs/interfaces.md): without it the arm's weight in water is unknown"
            )

    def on_restart(self, keep_through: int | None) -> None:
        super().on_restart(keep_through)
        self.profile = self.new_profile()
        self.start = None
        self.track = new_track(self.config.tracking)
        self.path_offset = PathOffset(self.config.reference.path_offset(), self.period)
        self.controller.pid.reset()

    def on_perception(self, perception: Perception, phase: PhaseState) -> None:
        observe(self, self.track, perception, phase)

    def stamped(self) -> bool:
        """Whether thrust goes out stamped (contract v2)."""
        mode = self.config.thrust_command
        if mode == "auto":
            return self.contract_version >= 2
        return mode == "stamped"

    def reference(self, now: float, offset: float, offset_rate: float) -> VehicleState:
        """The path's pose and body velocity at `now` [s], moved `offset` [m] to its left at `offset_rate`
        [m/s]."""
        distance, speed, _ = self.profile.sample(now)
        start = self.start if self.start is not None else np.zeros(3)
        heading, depth = self.config.reference.heading, self.config.reference.depth
        direction = np.array([math.cos(heading), math.sin(heading), 0.0])
        left = np.array([-math.sin(heading), math.cos(heading), 0.0])
        position = np.array([start[0], start[1], depth]) + distance * direction + offset * left
        half = 0.5 * heading
        return VehicleState(
            position,
            np.array([0.0, 0.0, math.sin(half), math.cos(half)]),
            np.array([speed, offset_rate, 0.0]),
            np.zeros(3),
        )

    def payload_weight(self, tick: Tick, state: VehicleState) -> np.ndarray:
        """The arm's weight in water on the vehicle at the tick's joint positions and estimated attitude
        [N, N m] (base_link)."""
        joints = tick.joints
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        gravity = quaternion_to_matrix(state.orientation).T @ np.array([0.0, 0.0, -self.config.vehicle.gravity])
        return self.robot.payload_weight_in_water(q, gravity)

    def answer(self, tick: Tick) -> None:
        if tick.odometry is None:
            return
        if self.start is None:
            self.start = vector_of(tick.odometry.pose.pose.position)
        phase = tick.phase
        if phase.phase in MOVING:
            self.profile.start(phase.start)
        elif phase.phase == Phase.ABORTED:
            self.profile.stop(phase.start)
        if phase.phase in AIMING and self.track.pose is not None:
            self.path_offset.aim(self.start, self.config.reference.heading, self.track.pose.translation)
        reference = self.reference(tick.time, *self.path_offset.step())
        state = state_of(tick.odometry)
        payload = self.payload_weight(tick, state) if self.config.vehicle.payload_feedforward else None
        thrust, _ = self.controller.update(state, reference, self.period, payload)
        values = [float(x) for x in thrust]
        if self.stamped():
            command = ThrusterCommand(thrust=values)
            command.header.stamp = to_stamp(tick.stamp)
            self.thrust_pub.publish(command)
        else:
            self.thrust_v1_pub.publish(Float64MultiArray(data=values))
        self.off_path(
            lambda: self.reference_pub.publish(
                odometry(
                    tick.stamp,
                    contract.WORLD,
                    contract.BASE_LINK,
                    reference.position,
                    reference.orientation,
                    reference.linear_velocity,
                    reference.angular_velocity,
                )
            )
        )


def main(args: list[str] | None = None) -> None:
    run_node(VehicleControllerNode, args, "vehicle_controller")
