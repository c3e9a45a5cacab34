"""Rotations, placements and Fossen's kinematics, on Pinocchio where it has them. Pure.

Quaternions are (x, y, z, w), as in geometry_msgs; world is ENU and bodies FLU (REP-103). Fossen's
equations live in NED/FRD: with F = diag(1, -1, -1) a vector in NED/FRD is F times the same vector in
ENU/FLU, and R_nb = F R_wb F.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]
FLIP = np.diag([1.0, -1.0, -1.0])
FLIP.setflags(write=False)


def quaternion_to_matrix(q: Array) -> Array:
    """Rotation matrix of a quaternion (x, y, z, w) (normalised first)."""
    return pin.Quaternion(float(q[3]), float(q[0]), float(q[1]), float(q[2])).normalized().toRotationMatrix()


def matrix_to_quaternion(rotation: Array) -> Array:
    """Quaternion (x, y, z, w) of a rotation matrix."""
    return np.asarray(pin.Quaternion(np.asarray(rotation, dtype=float)).coeffs(), dtype=float)


def placement(position: Array, quaternion: Array) -> pin.SE3:
    """A position [m] and a quaternion (x, y, z, w) as a Pinocchio placement."""
    return pin.SE3(quaternion_to_matrix(quaternion), np.asarray(position, dtype=float))


def homogeneous(rotation: Array, translation: Array | list[float]) -> Array:
    """4x4 homogeneous transform."""
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = translation
    return transform


def position_and_quaternion(transform: Array) -> tuple[Array, Array]:
    """The translation [m] and the quaternion (x, y, z, w) of a 4x4 homogeneous transform."""
    return transform[:3, 3], matrix_to_quaternion(transform[:3, :3])


def rotation_about(axis: str, angle: float) -> Array:
    """Rotation of `angle` [rad] about the x, y or z axis."""
    return np.asarray(pin.utils.rotate(axis, angle), dtype=float)


def roll_pitch_yaw(rotation: Array) -> Array:
    """Roll, pitch, yaw [rad] with R = Rz(yaw) Ry(pitch) Rx(roll): Fossen's zyx convention and URDF's rpy."""
    return np.asarray(pin.rpy.matrixToRpy(np.asarray(rotation, dtype=float)), dtype=float)


def euler_rate_matrix(euler: Array) -> Array:
    """T(eta_2) of eq 2: d(Theta)/dt = T(Theta) omega (Fossen 2011, eq 2.41).

    Args:
        euler: roll, pitch, yaw [rad].
    """
    phi, theta, _ = euler
    sphi, cphi, ttheta, ctheta = math.sin(phi), math.cos(phi), math.tan(theta), math.cos(theta)
    return np.array([[1.0, sphi * ttheta, cphi * ttheta], [0.0, cphi, -sphi], [0.0, sphi / ctheta, cphi / ctheta]])


def kinematic_jacobian(euler: Array) -> Array:
    """J_b^n(eta_2) of eq 2 = diag(R_b^n(Theta), T(Theta)), 6x6, maps nu to d(eta)/dt.

    Args:
        euler: roll, pitch, yaw [rad] (NED).
    """
    jacobian = np.zeros((6, 6))
    jacobian[:3, :3] = pin.rpy.rpyToMatrix(*(float(a) for a in euler))
    jacobian[3:, 3:] = euler_rate_matrix(euler)
    return jacobian


def wrap_angle(angle: Array | float) -> Array:
    """Angles [rad] wrapped into [-pi, pi)."""
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi
