"""Helpers for the physics tests and benchmarks: models built from the shipped parameter files, and a
closed grasp held by a stub controller (a PD on the vehicle pose and the arm joints, constant finger
torques), which is test scaffolding and not the stack's controllers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from iauv_sim.config import Robot
from iauv_sim.physics.model import IAUVModel, PhysicsOptions, RigidBodyState
from tests.support.configuration import object_model, robot, robot_tree

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
ZERO3 = np.zeros(3)


def robot_parameters() -> dict[str, Any]:
    """The robot's parameters as a mapping a test may change (then Robot.model_validate it)."""
    return robot_tree()


def make_model(
    robot_config: Robot | dict[str, Any] | None = None,
    manipulator: bool = True,
    check_coefficients: bool = True,
    **options: Any,
) -> IAUVModel:
    if robot_config is None:
        robot_config = robot()
    elif isinstance(robot_config, dict):
        robot_config = Robot.model_validate(robot_config)
    return IAUVModel(
        robot_config,
        object_model(),
        PhysicsOptions(**options),
        manipulator=manipulator,
        check_coefficients=check_coefficients,
    )


def at_rest(position: np.ndarray | None = None) -> RigidBodyState:
    return RigidBodyState(
        ZERO3.copy() if position is None else np.asarray(position, float), IDENTITY.copy(), ZERO3.copy(), ZERO3.copy()
    )


def finger_closing_angles(robot_config: Robot, object_radius: float) -> tuple[float, float]:
    """Finger joint angles putting the fingertip sphere on a coaxial cylinder with its tip frame's x axis
    along the inward normal: theta8 + theta9 = -pi/4 (the 45 deg tip frame), radial reach r_c + r_f."""
    gripper = robot_config.gripper
    length = gripper.phalanx_length
    reach = object_radius + gripper.fingertip_radius - gripper.hand_radius
    theta8 = math.asin((reach + length * math.sin(math.pi / 4)) / length)
    return theta8, -math.pi / 4 - theta8


class GraspScenario:
    """The arm straight down (q = 0), the fingers closed on the object, the object on the floor.

    Args:
        model: a model with manipulator; its floor height must be `floor_z()` of this scenario.
        grip: inward horizontal force of each fingertip [N], applied as tau = J^T f at the closing angles.
    """

    def __init__(self, model: IAUVModel, grip: float = 10.0) -> None:
        self.model = model
        theta8, theta9 = finger_closing_angles(model.robot, model.object.radius)
        self.joints = np.zeros(13)
        self.joints[7::2] = theta8
        self.joints[8::2] = theta9
        # Planar finger: tip radial coordinate r + l sin(t8) + l sin(t8 + t9), so a radial force -f needs
        # tau = J^T f = -f l [cos t8 + cos(t8 + t9), cos(t8 + t9)].
        length = model.robot.gripper.phalanx_length
        self.finger_torques = np.tile(
            -grip * length * np.array([math.cos(theta8) + math.cos(theta8 + theta9), math.cos(theta8 + theta9)]), 3
        )
        model.set_state(at_rest(), self.joints, None, at_rest())
        self.object_position = self._grasp_point()
        model.set_state(at_rest(), self.joints, None, at_rest(self.object_position))
        thrusters = model.robot.thrusters
        positions = np.asarray(thrusters.positions, float).reshape(-1, 3)
        directions = np.asarray(thrusters.directions, float).reshape(-1, 3)
        self.arm_stiffness = np.array([300.0, 300.0, 30.0, 200.0, 30.0, 60.0, 10.0])
        self.arm_damping = np.array([40.0, 40.0, 2.0, 25.0, 2.0, 5.0, 1.0])
        self.allocation = np.linalg.inv(np.vstack([directions.T, np.cross(positions, directions).T]))
        self.target = model.vehicle_state()
        self.error_integral = np.zeros(6)
        # Feed-forward: the generalized forces that hold the initial configuration still, -M a(no input).
        model.set_commands(np.zeros(6), np.zeros(13))
        self.static_balance = -model.core.mass_matrix() @ model.core.acceleration()

    def _grasp_point(self) -> np.ndarray:
        """Centre of the object: on the hand's axis, level with the fingertip centres."""
        palm = self.model.frame_placement("palm")
        tips = np.array([self.model.frame_placement(f"finger_{k}_distal")[:3, 3] for k in (1, 2, 3)])
        axis = palm[:3, 0]
        depth = float(np.mean((tips - palm[:3, 3]) @ axis))
        return palm[:3, 3] + depth * axis

    def floor_z(self) -> float:
        return float(self.object_position[2] - 0.5 * self.model.object.length)

    def control(self) -> None:
        """One 100 Hz tick of the stub controller: vehicle pose PID (world-frame error rotated into the body),
        arm joint PD to q = 0, constant finger torques pressing the tips horizontally inwards."""
        state = self.model.vehicle_state()
        rotation = pin.Quaternion(state.orientation[3], *state.orientation[:3]).toRotationMatrix()
        position_error = rotation.T @ (self.target.position - state.position)
        orientation_error = pin.log3(rotation.T)
        error = np.concatenate([position_error, orientation_error])
        self.error_integral += 0.01 * error
        wrench = (
            np.array([800.0, 800.0, 800.0, 300.0, 300.0, 300.0]) * error
            + np.array([600.0, 600.0, 600.0, 30.0, 60.0, 30.0]) * self.error_integral
            - np.concatenate([400.0 * state.linear_velocity, 120.0 * state.angular_velocity])
        )
        thrust = self.allocation @ (wrench + self.static_balance[:6])
        effort = np.zeros(13)
        q, dq = self.model.joint_positions(), self.model.joint_velocities()
        # Gains within the stability of a 10 ms zero-order hold for each joint's inertia (the rolls 3, 5, 7
        # turn little more than their rotors).
        effort[:7] = -self.arm_stiffness * q[:7] - self.arm_damping * dq[:7]
        effort[7:] = self.finger_torques - 0.02 * dq[7:]
        effort += self.static_balance[6:]
        self.model.set_commands(thrust, effort)

    def run(self, duration: float, tick: float = 0.01) -> None:
        for _ in range(round(duration / tick)):
            self.control()
            self.model.advance(tick)


def grasp_robot() -> Robot:
    """The robot with its hand coaxial with link 7 (gripper.mount_angle 0), so that with the arm at q = 0
    the hand points straight down over the upright object, as GraspScenario assumes."""
    return robot(gripper={"mount_angle": 0.0})


def grasp_model(**options: Any) -> tuple[IAUVModel, GraspScenario]:
    """A model and its closed-grasp scenario, with the floor under the object."""
    robot = grasp_robot()
    probe = make_model(robot, **options)
    floor = GraspScenario(probe).floor_z()
    model = make_model(robot, **{**options, "floor_z": floor})
    return model, GraspScenario(model)
