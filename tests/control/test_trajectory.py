"""iauv_control.trajectory: the blend of eqs 21-23 and the vehicle's speed profile (Table 8)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from iauv_control.trajectory import PoseTrajectory, SpeedProfile, blend


def test_blend_is_c2_from_one_to_zero() -> None:
    assert blend(0.0, 2.0) == (1.0, 0.0)
    assert blend(2.0, 2.0) == (0.0, 0.0)
    assert blend(1.0, 2.0)[0] == pytest.approx(0.5)


def test_trajectory_position_and_velocity_are_continuous_at_a_retarget() -> None:
    start = pin.SE3(np.eye(3), np.zeros(3))
    goal_a = pin.SE3(pin.exp3(np.array([0.0, 0.0, 1.0])), np.array([1.0, 0.0, 0.0]))
    goal_b = pin.SE3(pin.exp3(np.array([0.5, 0.0, 0.0])), np.array([0.0, 1.0, 0.5]))
    trajectory = PoseTrajectory(start)
    trajectory.retarget(0.0, 2.0, start, np.zeros(6))
    before, twist_before = trajectory.sample(0.8, goal_a, np.zeros(6))
    trajectory.retarget(0.8, 2.0, before, twist_before)
    after, twist_after = trajectory.sample(0.8, goal_b, np.zeros(6))
    assert after.translation == pytest.approx(before.translation, abs=1e-12)
    assert after.rotation == pytest.approx(before.rotation, abs=1e-12)
    assert twist_after == pytest.approx(twist_before, abs=1e-9)
    # and the motion reaches the new goal
    end, twist_end = trajectory.sample(2.8, goal_b, np.zeros(6))
    assert end.translation == pytest.approx(goal_b.translation) and np.linalg.norm(twist_end) < 1e-12


def test_trajectory_twist_is_the_derivative_of_its_pose() -> None:
    start = pin.SE3(pin.exp3(np.array([0.1, 0.2, 0.3])), np.array([0.1, 0.0, 0.2]))
    goal = pin.SE3(pin.exp3(np.array([0.0, -0.4, 1.0])), np.array([1.0, 0.5, -0.3]))
    goal_velocity = np.array([0.1, -0.05, 0.0, 0.0, 0.0, 0.2])

    def moving_goal(t: float) -> pin.SE3:
        return pin.SE3(pin.exp3(goal_velocity[3:] * t) @ goal.rotation, goal.translation + goal_velocity[:3] * t)

    trajectory = PoseTrajectory(start)
    trajectory.retarget(0.0, 2.0, start, np.array([0.2, 0.0, 0.0, 0.0, 0.3, 0.0]))
    for t in (0.3, 1.1, 1.7):
        pose, twist = trajectory.sample(t, moving_goal(t), goal_velocity)
        later, _ = trajectory.sample(t + 1e-6, moving_goal(t + 1e-6), goal_velocity)
        assert (later.translation - pose.translation) / 1e-6 == pytest.approx(twist[:3], abs=1e-5)
        assert pin.log3(later.rotation @ pose.rotation.T) / 1e-6 == pytest.approx(twist[3:], abs=1e-5)


def test_speed_profile_reaches_cruise_in_the_ramp_and_never_slows() -> None:
    profile = SpeedProfile(0.25, 5.0)
    profile.start(1.0)
    times = np.arange(0.0, 12.0, 0.01)
    samples = np.array([profile.sample(t) for t in times])
    assert samples[times < 1.0, 1] == pytest.approx(0.0)
    assert samples[times >= 6.0, 1] == pytest.approx(0.25)
    assert np.all(np.diff(samples[:, 1]) >= -1e-12)
    assert np.max(np.abs(np.diff(samples[:, 1]))) < 0.01 * 0.25  # continuous speed
    distance = np.cumsum(samples[:, 1]) * 0.01
    assert samples[-1, 0] == pytest.approx(distance[-1], abs=0.01)
    profile.stop(8.0)
    stopping = np.array([profile.sample(t) for t in np.arange(8.0, 14.0, 0.01)])
    assert stopping[0, 1] == pytest.approx(0.25) and stopping[-1, 1] == pytest.approx(0.0)
    assert np.all(np.diff(stopping[:, 0]) >= 0.0)
