"""Closed-loop inverse kinematics of the arm (eqs 30-31) and its joint PIDs (eq 32). Pure.

qdot = J*(q) [Pdot_d + K_p e_p; w_d + K_o e_o] + N_J qdot_0 (eq 30) with the damped least-squares
inverse J* = J^T (J J^T + k^2 I)^-1 (eq 31), the orientation error from unit quaternions (Sciavicco &
Siciliano 2000: e_o = eta_e eps_d - eta_d eps_e - S(eps_d) eps_e), and qdot_0 the gradient of the
manipulability sqrt(det(J J^T)) projected on the null space of J by N_J = I - J^+ J (the exact projector,
so that the secondary task never changes the end effector's velocity). A second secondary objective,
in the same null space, keeps the joints away from their limits (the gradient of
-sum(((q - q_mid) / (q_max - q_min))^2), Liegeois 1977), so that the redundancy does not drift into them.
A free axis drops the rotation about it from the task (5 of 6 DOF), for goals whose roll about an axis
does not matter (a camera's pointing, a hand over an object symmetric about that axis).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from iauv_common.contract import ARM_JOINTS
from iauv_common.robot_model import RobotModel
from numpy.typing import NDArray

Array = NDArray[np.float64]


def quaternion_error(desired: Array, actual: Array) -> Array:
    """e_o from rotation matrices (both in the same frame): zero when they coincide, sin(angle / 2)
    times the axis of the rotation from actual to desired (expressed in their common frame)."""
    qd = pin.Quaternion(desired)
    qe = pin.Quaternion(actual)
    if qd.dot(qe) < 0.0:  # the same rotation, shortest way
        qe = pin.Quaternion(-qe.coeffs())
    eta_e, eps_e = qe.w, qe.vec()
    eta_d, eps_d = qd.w, qd.vec()
    return eta_e * eps_d - eta_d * eps_e - np.cross(eps_d, eps_e)


def damped_inverse(jacobian: Array, damping: float) -> Array:
    """J* = J^T (J J^T + k^2 I)^-1 (eq 31)."""
    return jacobian.T @ np.linalg.inv(jacobian @ jacobian.T + damping**2 * np.eye(jacobian.shape[0]))


def perpendicular_basis(axis: Array) -> Array:
    """2 x 3: two orthonormal rows perpendicular to the unit vector `axis`."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    first = np.cross(axis, helper)
    first /= np.linalg.norm(first)
    return np.vstack([first, np.cross(axis, first)])


def null_space_projector(jacobian: Array) -> Array:
    """N_J = I - J^+ J with the Moore-Penrose pseudo-inverse."""
    return np.eye(jacobian.shape[1]) - np.linalg.pinv(jacobian) @ jacobian


@dataclass(frozen=True)
class ClikGains:
    position: float  # K_p [1/s]
    orientation: float  # K_o [1/s]
    damping: float  # k of eq 31
    null_space: float  # gain of the manipulability gradient [rad/s per unit of gradient]
    max_joint_speed: float  # |qdot| limit [rad/s]
    joint_limit: float = 0.0  # gain of the joint-range gradient [rad/s]


class Clik:
    """Integrates joint references q_r that make arm_flange follow a pose (in arm_base)."""

    def __init__(self, robot: RobotModel, gains: ClikGains, frame: str = "arm_flange") -> None:
        self.robot = robot
        self.gains = gains
        self.frame = frame
        arm = [robot.q_index[name] for name in ARM_JOINTS]
        self.lower = robot.lower[arm]
        self.upper = robot.upper[arm]

    def manipulability_gradient(self, q: Array, step: float = 1e-6) -> Array:
        base = self.robot.manipulability(q, self.frame)
        gradient = np.zeros(7)
        arm = self.robot.arm_positions(q)
        for k in range(7):
            moved = arm.copy()
            moved[k] += step
            gradient[k] = (self.robot.manipulability(self.robot.with_arm(q, moved), self.frame) - base) / step
        return gradient

    def velocity(
        self, q: Array, goal: pin.SE3, goal_twist: Array, free_axis: Array | None = None
    ) -> tuple[Array, Array, Array]:
        """Joint velocities of eq 30 at configuration q, and the position and orientation errors.
        With `free_axis` (a unit vector in arm_base) the rotation about it is left free: the task
        drops that component of the angular velocity and of the orientation error (5 of 6 DOF)."""
        current = self.robot.placement(q, self.frame)
        jacobian = self.robot.arm_jacobian(q, self.frame)
        e_p = goal.translation - current.translation
        e_o = quaternion_error(goal.rotation, current.rotation)
        task = np.concatenate(
            [goal_twist[:3] + self.gains.position * e_p, goal_twist[3:] + self.gains.orientation * e_o]
        )
        if free_axis is not None:
            basis = perpendicular_basis(np.asarray(free_axis, dtype=float))
            jacobian = np.vstack([jacobian[:3], basis @ jacobian[3:]])
            task = np.concatenate([task[:3], basis @ task[3:]])
            e_o = basis.T @ (basis @ e_o)
        qdot = damped_inverse(jacobian, self.gains.damping) @ task
        secondary = np.zeros(7)
        if self.gains.null_space > 0.0:
            secondary += self.gains.null_space * self.manipulability_gradient(q)
        if self.gains.joint_limit > 0.0:
            arm = self.robot.arm_positions(q)
            span = self.upper - self.lower
            secondary += self.gains.joint_limit * (-2.0 * (arm - 0.5 * (self.upper + self.lower)) / span**2) * span
        if np.any(secondary):
            qdot += null_space_projector(jacobian) @ secondary
        peak = float(np.max(np.abs(qdot)))
        if peak > self.gains.max_joint_speed:
            qdot *= self.gains.max_joint_speed / peak
        return qdot, e_p, e_o

    def step(
        self, q_reference: Array, goal: pin.SE3, goal_twist: Array, dt: float, free_axis: Array | None = None
    ) -> tuple[Array, Array, Array, Array]:
        """One period: new arm joint references (integrated qdot, within the joint limits), qdot, e_p, e_o.

        Args:
            q_reference: full configuration whose arm joints are the current references [rad].
            goal: desired pose of the frame in arm_base; goal_twist: its [v; w] in arm_base axes.
            dt: period [s].
            free_axis: an axis (arm_base) about which the rotation is left free, or None.
        """
        qdot, e_p, e_o = self.velocity(q_reference, goal, goal_twist, free_axis)
        arm = np.clip(self.robot.arm_positions(q_reference) + qdot * dt, self.lower, self.upper)
        return self.robot.with_arm(q_reference, arm), qdot, e_p, e_o
