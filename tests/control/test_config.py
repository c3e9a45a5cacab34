"""iauv_control.config: the settings the controllers' schema derives. The grasp's durations keep the
paper's speeds exactly as they were and shrink above the speed they are laid out for; the arm and the
grip take above_design_speed's settings there, whose safety height keeps the open fingers clear of the
object while the hand comes over it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from iauv_common.parameter_files import package_defaults
from iauv_common.validation import ConfigurationError

from iauv_control.finger_kinematics import fingertip_position
from iauv_control.grasp_targets import raised
from tests.support.configuration import control, object_model, robot_model, sequencer
from tests.support.rehearsal import default_grasp


@pytest.mark.parametrize("speed", [0.1, 0.2, 0.25])
def test_the_grasp_keeps_its_durations_up_to_the_design_speed(speed: float) -> None:
    """Exactly 1, not nearly: the missions at the paper's speeds must compute what they did before."""
    p = control(reference={"cruise_speed": speed})
    assert p.reference.grasp_design_speed == 0.25
    assert p.reference.grasp_time_scale() == 1.0
    assert _same(p.arm.motion(p.reference.grasp_time_scale()), p.arm.motion())
    assert _same(p.gripper.motion(p.reference.grasp_time_scale()), p.gripper.motion())


def _same(a: object, b: object) -> bool:
    """Two frozen dataclasses with numpy fields: every field equal."""
    return all(
        np.array_equal(getattr(a, f.name), getattr(b, f.name))
        if isinstance(getattr(a, f.name), np.ndarray)
        else getattr(a, f.name) == getattr(b, f.name)
        for f in dataclasses.fields(a)
    )


@pytest.mark.parametrize("speed", [0.3, 0.4, 0.5])
def test_faster_the_grasp_lasts_as_far_as_it_does_at_the_design_speed(speed: float) -> None:
    """The vehicle's travel during the approach's shortest blends, the descent, the closing and the
    squeeze is the design speed's."""
    p = control(reference={"cruise_speed": speed})
    scale = p.reference.grasp_time_scale()
    assert scale == pytest.approx(0.25 / speed)
    arm, arm_nominal = p.arm.motion(scale), p.arm.motion()
    gripper, gripper_nominal = p.gripper.motion(scale), p.gripper.motion()
    for shortened, nominal in [
        (arm.tracking_time, arm_nominal.tracking_time),
        (arm.positioning_time, arm_nominal.positioning_time),
        (arm.descend_time, arm_nominal.descend_time),
        (gripper.close_delay, gripper_nominal.close_delay),
        (gripper.close_time, gripper_nominal.close_time),
        (gripper.squeeze_time, gripper_nominal.squeeze_time),
    ]:
        assert speed * shortened == pytest.approx(0.25 * nominal)  # metres travelled [m]
    # what does not belong to the grasp stays: the lift, the carry, the opening after an abort
    assert (arm.lift_time, arm.carry_time) == (arm_nominal.lift_time, arm_nominal.carry_time)
    assert gripper.open_time == gripper_nominal.open_time


def test_a_design_speed_that_is_not_a_speed_is_refused() -> None:
    with pytest.raises(ConfigurationError) as raised:
        control(reference={"grasp_design_speed": 0.0})
    assert any("grasp_design_speed" in problem for problem in raised.value.problems), raised.value.problems


@pytest.mark.parametrize("speed", [0.1, 0.2, 0.25])
def test_up_to_the_design_speed_the_arm_and_the_grip_keep_their_own_settings(speed: float) -> None:
    shipped = package_defaults("iauv_control", "control")
    p = control(reference={"cruise_speed": speed})
    assert p.arm.model_dump() == shipped["arm"]
    assert p.gripper.model_dump() == shipped["gripper"]


@pytest.mark.parametrize("speed", [0.3, 0.4, 0.5])
def test_above_the_design_speed_the_arm_is_faster_and_the_grip_balanced(speed: float) -> None:
    shipped = package_defaults("iauv_control", "control")
    faster = {"joint_bandwidth": 2.0, "max_joint_speed": 1.9, "balance_floor": 0.65, "safety_height": 0.09}
    p = control(reference={"cruise_speed": speed}, above_design_speed=faster)
    assert (p.arm.joint_bandwidth, p.arm.max_joint_speed, p.gripper.balance_floor) == (2.0, 1.9, 0.65)
    assert p.arm.joint_gains().bandwidth == 2.0 and p.arm.clik_gains().max_joint_speed == 1.9
    assert p.arm.motion().safety_height == 0.09
    # nothing else moves
    arm = {"joint_bandwidth": 2.0, "max_joint_speed": 1.9, "safety_height": 0.09}
    assert p.arm.model_dump() == shipped["arm"] | arm
    assert p.gripper.model_dump() == shipped["gripper"] | {"balance_floor": 0.65}
    assert p.above_design_speed.model_dump() == faster


def open_tips_over_the_top(speed: float) -> list[float]:
    """Each open tip sphere's lowest point over the default object's top [m], the palm at its
    positioning goal (the planned grasp raised by the safety height at `speed` [m/s]) and as far below
    it as the sequencer still calls aligned."""
    robot, obj, c = robot_model(), object_model(), control(reference={"cruise_speed": speed})
    grasp = default_grasp(robot)
    lowest_palm = raised(grasp.palm, c.arm.safety_height - sequencer().phases.aligned_height)
    tip = np.append(fingertip_position(np.asarray(c.gripper.open, float), robot.fingers), 0.0)  # frame 7 [m]
    over = []
    for base in robot.fingers.base_in_palm:
        centre = lowest_palm.act(base.act(tip))  # object frame [m]
        assert np.hypot(centre[0], centre[1]) - robot.fingertip_radius > obj.radius + 0.02  # around it
        over.append(float(centre[2] - robot.fingertip_radius - obj.length / 2))
    return over


@pytest.mark.parametrize("speed", [0.3, 0.4, 0.5])
def test_above_the_design_speed_the_open_fingertips_pass_over_the_objects_top(speed: float) -> None:
    """A hand catching up with the passing object sweeps over it (at the paper's safety height a finger
    struck its side: seed 11 at 0.3 m/s, tests/e2e/test_above_the_paper_speed.py)."""
    assert min(open_tips_over_the_top(speed)) >= 0.01


def test_at_the_papers_speeds_the_open_fingertips_hang_below_the_objects_top() -> None:
    """Where the paper's 0.05 m stays (the campaigns at 0.1-0.25 m/s ran with it): a hand that has not
    caught up with the object can touch its side there."""
    assert min(open_tips_over_the_top(0.25)) < 0.0
