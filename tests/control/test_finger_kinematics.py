"""iauv_control.finger_kinematics: the planar finger against the URDF."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_control import finger_kinematics as fk
from tests.support.configuration import robot_model


def test_finger_kinematics_agree_with_the_urdf() -> None:
    robot = robot_model()
    rng = np.random.default_rng(6)
    g = robot.fingers
    for _ in range(20):
        angles = rng.uniform(-1.0, 1.0, 2)
        q = robot.configuration({"finger_2_joint_1": angles[0], "finger_2_joint_2": angles[1]})
        base = robot.placement_in_base(q, "finger_2_base")
        tip = base.actInv(robot.placement_in_base(q, "finger_2_tip"))
        assert tip.translation[:2] == pytest.approx(fk.fingertip_position(angles, g), abs=1e-12)
        assert math.atan2(tip.rotation[1, 0], tip.rotation[0, 0]) == pytest.approx(fk.fingertip_angle(angles, g))
        assert fk.angles_for_tip_pose(tip.translation[:2], fk.fingertip_angle(angles, g), g) == pytest.approx(angles)
        step = 1e-7
        numeric = np.column_stack(
            [(fk.fingertip_position(angles + step * e, g) - fk.fingertip_position(angles, g)) / step for e in np.eye(2)]
        )
        assert fk.jacobian(angles, g) == pytest.approx(numeric, abs=1e-6)
