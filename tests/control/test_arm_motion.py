"""The arm's motion design: the CLIK with a free axis and a kinematic rehearsal of
the whole task (the real arm reference and phase machine, the arm exactly on its references)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.robot_model import RobotModel

from iauv_control.clik import Clik, ClikGains, perpendicular_basis
from tests.support.configuration import robot_model
from tests.support.rehearsal import rehearse


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return robot_model()


def test_perpendicular_basis_is_orthonormal_and_normal_to_the_axis() -> None:
    for axis in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([0.6, -0.8, 0.0])):
        basis = perpendicular_basis(axis)
        assert basis @ basis.T == pytest.approx(np.eye(2), abs=1e-12)
        assert basis @ axis == pytest.approx(np.zeros(2), abs=1e-12)


def test_a_free_axis_lets_the_hand_follow_an_object_passing_beside_the_vehicle(robot: RobotModel) -> None:
    """The hand held upright over a point that passes the shoulder at 0.25 m/s, 0.45 m to the side: with
    its roll about the vertical free the CLIK follows within millimetres; holding the roll as well it
    cannot (the arm has no joint about the hand's axis)."""
    vertical = robot.base_to_arm.rotation.T @ np.array([0.0, 0.0, 1.0])

    def follow(free: bool) -> float:
        clik = Clik(robot, ClikGains(8.0, 8.0, 0.05, 0.5, 1.5, 0.5), "palm")
        q = robot.with_arm(robot.configuration({}), np.array([1.61, 0.96, -1.57, 0.35, 2.85, 0.66, -2.89]))
        start = robot.placement_in_base(q, "palm").translation.copy()
        roll = robot.placement(q, "palm").rotation
        worst = 0.0
        for k in range(int(1.2 / 0.25 / 0.01)):
            target = np.array([start[0] - 0.25 * k * 0.01, 0.45, -0.48])
            palm = robot.placement(q, "palm").rotation
            x = -vertical
            y = (palm if free else roll)[:, 1] - x * ((palm if free else roll)[:, 1] @ x)
            y /= np.linalg.norm(y)
            goal = robot.base_to_arm.actInv(
                pin.SE3(robot.base_to_arm.rotation @ np.column_stack([x, y, np.cross(x, y)]), target)
            )
            twist = np.concatenate([robot.base_to_arm.rotation.T @ np.array([-0.25, 0.0, 0.0]), np.zeros(3)])
            q, _, _, _ = clik.step(q, goal, twist, 0.01, vertical if free else None)
            if k > 50:
                worst = max(worst, float(np.linalg.norm(robot.placement_in_base(q, "palm").translation - target)))
        return worst

    assert follow(free=True) < 0.01
    assert follow(free=False) > 0.05


@pytest.mark.parametrize("speed", [0.1, 0.2, 0.25])
def test_the_task_rehearsed_kinematically_completes_at_the_papers_speeds(speed: float) -> None:
    result = rehearse(speed)
    assert result.final_phase == "COMPLETED", result.phases
    assert [p for _, p, _ in result.phases] == [
        "NAVIGATION",
        "TRACKING",
        "POSITIONING",
        "GRASPING",
        "LIFTING",
        "COMPLETED",
    ]
    assert result.grasp_offset < 0.01  # the palm stays within 1 cm of its grasp pose while the fingers close
    assert result.clik_error["GRASPING"] < 0.005 and result.clik_error["POSITIONING"] < 0.02
    assert result.limit_margin > 0.05  # no joint reference at its limit
    assert 0.2 < result.object_at_grasp < 0.8  # well inside the reach, ahead of the shoulder


@pytest.mark.parametrize("speed", [0.3, 0.35, 0.4, 0.45, 0.5])
def test_above_the_design_speed_the_rehearsed_grasp_keeps_the_palm_on_its_pose(speed: float) -> None:
    # The rehearsal runs the settings of its speed (the approach's and the grasp's durations shrunk,
    # above_design_speed's arm). With the approach's blends at their 3 s at every speed the hand came
    # over the object late: at 0.40 m/s the grasp began with the object 0.25 m ahead of the shoulder
    # and the shoulder roll (joint 1) reached its limit 0.45 s into it, the palm 13 cm off its grasp
    # pose; at 0.45 m/s the shoulder roll reached it while positioning, which timed out
    # (docs/results.md, "Above the paper's speed"). Shrunk, the grasp begins near the grasp station
    # (0.45 m ahead of the shoulder) at every speed.
    result = rehearse(speed)
    assert result.final_phase == "COMPLETED", result.phases
    assert result.grasp_offset < 0.01
    assert result.clik_error["GRASPING"] < 0.006 and result.clik_error["POSITIONING"] < 0.02
    assert 0.35 < result.object_at_grasp < 0.6


def test_the_rehearsal_fails_when_the_object_is_out_of_reach() -> None:
    result = rehearse(0.25, object_xy=(3.0, 1.6), duration=30.0)
    assert result.final_phase != "COMPLETED"
