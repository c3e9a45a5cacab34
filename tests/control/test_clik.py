"""iauv_control.clik: the CLIK of eqs 30-31, its null space and its limits."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.robot_model import RobotModel

from iauv_control.clik import Clik, ClikGains, damped_inverse, null_space_projector, quaternion_error
from tests.support.configuration import robot_model


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return robot_model()


def random_arm(robot: RobotModel, rng: np.random.Generator) -> np.ndarray:
    q = robot.configuration({})
    return robot.with_arm(q, rng.uniform(-2.0, 2.0, 7))


def test_clik_converges_to_reachable_targets(robot: RobotModel) -> None:
    """Targets reached by configurations up to 0.4 rad per joint away from the start (tracking, not global IK)."""
    rng = np.random.default_rng(0)
    clik = Clik(robot, ClikGains(20.0, 20.0, 0.01, 0.0, 10.0, joint_limit=1.0))
    for _ in range(10):
        q = robot.with_arm(robot.configuration({}), rng.uniform(-1.5, 1.5, 7))
        goal = robot.placement(robot.with_arm(q, robot.arm_positions(q) + rng.uniform(-0.4, 0.4, 7)), "arm_flange")
        start = np.linalg.norm(goal.translation - robot.placement(q, "arm_flange").translation)
        for _ in range(3000):
            q, _, e_p, e_o = clik.step(q, goal, np.zeros(6), 0.01)
        assert np.linalg.norm(e_p) < 1e-6 * max(1.0, start) and np.linalg.norm(e_o) < 1e-6


def test_clik_stays_bounded_at_an_unreachable_target(robot: RobotModel) -> None:
    clik = Clik(robot, ClikGains(10.0, 10.0, 0.05, 0.0, 1.5))
    q = random_arm(robot, np.random.default_rng(1))
    goal = pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0]))  # far beyond the reach
    for _ in range(1000):
        q, qdot, _, _ = clik.step(q, goal, np.zeros(6), 0.01)
        assert np.all(np.isfinite(q)) and np.max(np.abs(qdot)) <= 1.5 + 1e-9


def test_null_space_term_does_not_change_the_task_velocity(robot: RobotModel) -> None:
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = random_arm(robot, rng)
        jacobian = robot.arm_jacobian(q)
        gains = ClikGains(5.0, 5.0, 0.0, 0.0, 1e3)
        with_null = Clik(robot, ClikGains(5.0, 5.0, 0.0, 100.0, 1e3, joint_limit=1.0))
        goal = robot.placement(robot.with_arm(q, robot.arm_positions(q) + 0.1), "arm_flange")
        qdot_a, _, _ = Clik(robot, gains).velocity(q, goal, np.zeros(6))
        qdot_b, _, _ = with_null.velocity(q, goal, np.zeros(6))
        assert np.linalg.norm(qdot_b - qdot_a) > 1e-4  # the secondary task does something
        assert jacobian @ qdot_b == pytest.approx(jacobian @ qdot_a, abs=1e-9)
        assert jacobian @ null_space_projector(jacobian) == pytest.approx(np.zeros((6, 7)), abs=1e-10)


def test_damped_inverse_and_quaternion_error() -> None:
    jacobian = np.random.default_rng(3).normal(size=(6, 7))
    assert jacobian @ damped_inverse(jacobian, 0.0) == pytest.approx(np.eye(6))
    rotation = pin.exp3(np.array([0.0, 0.0, 0.2]))
    assert quaternion_error(rotation, np.eye(3)) == pytest.approx([0.0, 0.0, math.sin(0.1)])
