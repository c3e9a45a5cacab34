"""The fingers' references phase by phase (iauv_control.gripper_reference): open, the closing blend
onto the planned contacts, touch-then-squeeze, the opening after an abort."""

from __future__ import annotations

import numpy as np
import pytest
from iauv_common.contract import Phase

from iauv_control import finger_kinematics as fk
from iauv_control.gripper_reference import GripperReference, contact_targets
from tests.support.configuration import control, robot_model

ALL, TWO = [True, True, True], [True, True, False]


def reference() -> tuple[GripperReference, object]:
    robot = robot_model()
    motion = control().gripper.motion()
    angles = np.radians([10.0, 130.0, 250.0])
    normals = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)])
    targets = contact_targets(0.025 * normals, normals, robot.fingertip_radius, robot.fingers, motion.reach_beyond)
    return GripperReference(motion, robot.fingers, targets), motion


def test_the_hand_stays_open_until_grasping_and_closes_onto_the_contacts_after_the_delay() -> None:
    gripper, m = reference()
    open_position = fk.fingertip_position(m.open_angles, gripper.geometry)
    for phase in (Phase.NAVIGATION, Phase.TRACKING, Phase.POSITIONING):
        references, setpoint = gripper.update(1.0, phase, 0.0, [False] * 3)
        assert setpoint == 0.0 and all(np.allclose(r.position, open_position) for r in references)
    references, _ = gripper.update(m.close_delay * 0.5, Phase.GRASPING, 0.0, [False] * 3)
    assert all(np.allclose(r.position, open_position) for r in references)  # the palm is still coming down
    references, _ = gripper.update(m.close_delay + m.close_time, Phase.GRASPING, 0.0, [False] * 3)
    for r, (target, angle) in zip(references, gripper.targets, strict=True):
        assert r.position == pytest.approx(target) and r.approach == pytest.approx(angle)
        assert np.allclose(r.velocity, 0.0)


def test_the_fingers_touch_lightly_until_all_three_do_then_squeeze_to_the_setpoint() -> None:
    gripper, m = reference()
    assert gripper.grip_force(1.0, Phase.GRASPING, TWO) == m.touch_force
    assert gripper.grip_force(1.1, Phase.GRASPING, ALL) == pytest.approx(m.touch_force)
    halfway = gripper.grip_force(1.1 + m.squeeze_time / 2, Phase.GRASPING, ALL)
    assert m.touch_force < halfway < m.force_setpoint
    assert gripper.grip_force(1.1 + m.squeeze_time, Phase.GRASPING, ALL) == pytest.approx(m.force_setpoint)
    assert gripper.grip_force(1.2 + m.squeeze_time, Phase.GRASPING, TWO) == m.touch_force  # a finger lost it
    assert gripper.grip_force(9.0, Phase.LIFTING, TWO) == m.force_setpoint  # lifting holds the grip


def test_an_abort_opens_the_hand_from_where_it_was() -> None:
    gripper, m = reference()
    closed, _ = gripper.update(5.0, Phase.GRASPING, 0.0, ALL)
    start, setpoint = gripper.update(6.0, Phase.ABORTED, 6.0, ALL)
    assert setpoint == 0.0
    for r, c in zip(start, closed, strict=True):
        assert r.position == pytest.approx(c.position)
    opened, _ = gripper.update(6.0 + m.open_time, Phase.ABORTED, 6.0, ALL)
    open_position = fk.fingertip_position(m.open_angles, gripper.geometry)
    assert all(np.allclose(r.position, open_position) for r in opened)
