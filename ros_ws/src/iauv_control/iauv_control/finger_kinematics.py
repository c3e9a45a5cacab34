"""Kinematics of one finger, a planar two-link manipulator (Table 5, Figure 7), in its frame 7:
x along the hand's axis (outwards of the palm), y radial outwards, z the joint axes. Pure."""

from __future__ import annotations

import math

import numpy as np
from iauv_common.robot_model import FingerGeometry
from numpy.typing import NDArray

Array = NDArray[np.float64]


def fingertip_position(q: Array, g: FingerGeometry) -> Array:
    """Origin of D-H frame 9 (the tip sphere's centre) in frame 7 [m], planar (x, y)."""
    t8, t89 = q[0], q[0] + q[1]
    return np.array(
        [
            g.proximal_length * math.cos(t8) + g.distal_length * math.cos(t89),
            g.proximal_length * math.sin(t8) + g.distal_length * math.sin(t89),
        ]
    )


def fingertip_angle(q: Array, g: FingerGeometry) -> float:
    """Angle of the fingertip frame's x axis (the approach axis) from frame 7's x axis [rad]."""
    return float(q[0] + q[1] + g.tip_angle)


def jacobian(q: Array, g: FingerGeometry) -> Array:
    """2x2 planar Jacobian d(x, y)/d(theta8, theta9)."""
    t8, t89 = q[0], q[0] + q[1]
    l1, l2 = g.proximal_length, g.distal_length
    return np.array(
        [
            [-l1 * math.sin(t8) - l2 * math.sin(t89), -l2 * math.sin(t89)],
            [l1 * math.cos(t8) + l2 * math.cos(t89), l2 * math.cos(t89)],
        ]
    )


def jacobian_rate_times_velocity(q: Array, qdot: Array, g: FingerGeometry) -> Array:
    """dJ/dt qdot of the planar finger."""
    t8, t89 = q[0], q[0] + q[1]
    w8, w89 = qdot[0], qdot[0] + qdot[1]
    l1, l2 = g.proximal_length, g.distal_length
    return -np.array(
        [
            l1 * math.cos(t8) * w8**2 + l2 * math.cos(t89) * w89**2,
            l1 * math.sin(t8) * w8**2 + l2 * math.sin(t89) * w89**2,
        ]
    )


def angles_for_tip_pose(position: Array, angle: float, g: FingerGeometry) -> Array:
    """Joint angles putting the tip frame at `position` (frame 7, planar) with approach `angle`: the
    finger's frame 8 lies l2 back along the second phalanx (the first step of the decoupling)."""
    distal = angle - g.tip_angle
    middle = np.asarray(position, dtype=float) - g.distal_length * np.array([math.cos(distal), math.sin(distal)])
    theta8 = math.atan2(middle[1], middle[0])
    return np.array([theta8, distal - theta8])
