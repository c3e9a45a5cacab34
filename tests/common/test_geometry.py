"""iauv_common.geometry: rotations through Pinocchio and Fossen's J(eta) of eq 2."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.geometry import (
    homogeneous,
    kinematic_jacobian,
    matrix_to_quaternion,
    position_and_quaternion,
    quaternion_to_matrix,
    roll_pitch_yaw,
    rotation_about,
    wrap_angle,
)


def test_quaternions_and_matrices_round_trip() -> None:
    rotation = pin.exp3(np.array([0.3, -0.5, 1.2]))
    q = matrix_to_quaternion(rotation)
    assert np.linalg.norm(q) == pytest.approx(1.0) and quaternion_to_matrix(q) == pytest.approx(rotation)
    assert matrix_to_quaternion(np.eye(3)) == pytest.approx([0.0, 0.0, 0.0, 1.0])
    assert quaternion_to_matrix(np.array([0.0, 0.0, math.sin(0.2), math.cos(0.2)])) == pytest.approx(
        rotation_about("z", 0.4)
    )


def test_a_homogeneous_transform_splits_back_into_its_translation_and_quaternion() -> None:
    rotation, translation = pin.exp3(np.array([-0.4, 0.9, 0.2])), np.array([1.5, -0.25, 3.0])
    position, quaternion = position_and_quaternion(homogeneous(rotation, translation))
    assert position == pytest.approx(translation) and quaternion_to_matrix(quaternion) == pytest.approx(rotation)


def test_roll_pitch_yaw_is_the_zyx_convention() -> None:
    rotation = rotation_about("z", 0.7) @ rotation_about("y", -0.2) @ rotation_about("x", 0.1)
    assert roll_pitch_yaw(rotation) == pytest.approx([0.1, -0.2, 0.7])


def test_jacobian_maps_body_velocity_to_ned_rates() -> None:
    euler = np.array([0.1, -0.2, 0.7])
    jacobian = kinematic_jacobian(euler)
    assert jacobian[:3, :3] @ jacobian[:3, :3].T == pytest.approx(np.eye(3))
    # T(Theta) at zero roll and pitch is the identity
    assert kinematic_jacobian(np.array([0.0, 0.0, 1.0]))[3:, 3:] == pytest.approx(np.eye(3))


def test_angles_wrap_into_minus_pi_pi() -> None:
    assert wrap_angle(np.array([3.5, -3.5, 0.2])) == pytest.approx([3.5 - 2 * math.pi, 2 * math.pi - 3.5, 0.2])
