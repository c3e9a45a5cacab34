"""iauv_control.decoupling: the geometric decoupling of eqs 28-29 recovers the palm."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import FINGERS
from iauv_common.robot_model import RobotModel

from iauv_control.decoupling import palm_from_fingertips
from tests.support.configuration import robot_model


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return robot_model()


def finger_tips(robot: RobotModel, palm: pin.SE3, angles: np.ndarray) -> list[pin.SE3]:
    """Fingertip frames from a palm pose and finger joint angles, by the robot's own kinematics."""
    q = robot.configuration({f"{f}_joint_{k + 1}": angles[2 * i + k] for i, f in enumerate(FINGERS) for k in (0, 1)})
    model_palm = robot.placement_in_base(q, "palm")
    tips = [robot.placement_in_base(q, f"{f}_tip") for f in FINGERS]
    return [palm * model_palm.actInv(tip) for tip in tips]


@pytest.mark.parametrize("kind", ["open", "closed"])
def test_decoupling_recovers_the_palm_pose(robot: RobotModel, kind: str) -> None:
    rng = np.random.default_rng(4 if kind == "open" else 5)
    g = robot.fingers
    for _ in range(50):
        palm = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
        # open: the middle joints (frames 8) outside the hand's radius (theta8 > 0); closed: inside
        first = rng.uniform(0.1, 1.2, 3) if kind == "open" else rng.uniform(-1.2, -0.1, 3)
        angles = np.ravel(np.column_stack([first, rng.uniform(-1.5, 1.0, 3)]))
        tips = finger_tips(robot, palm, angles)
        recovered = palm_from_fingertips(tips, g)
        assert np.abs(recovered.translation - palm.translation).max() < 1e-9
        assert np.abs(recovered.rotation - palm.rotation).max() < 1e-9
