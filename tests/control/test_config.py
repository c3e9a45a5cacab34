"""iauv_control.config: the settings the controllers' schema derives. The grasp's durations keep the
paper's speeds exactly as they were and shrink above the speed they are laid out for; the arm and the
grip take above_design_speed's settings there."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from iauv_common.parameter_files import package_defaults
from iauv_common.validation import ConfigurationError

from tests.support.configuration import control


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
    """The vehicle's travel during the descent, the closing and the squeeze is the design speed's."""
    p = control(reference={"cruise_speed": speed})
    scale = p.reference.grasp_time_scale()
    assert scale == pytest.approx(0.25 / speed)
    arm, arm_nominal = p.arm.motion(scale), p.arm.motion()
    gripper, gripper_nominal = p.gripper.motion(scale), p.gripper.motion()
    for shortened, nominal in [
        (arm.descend_time, arm_nominal.descend_time),
        (gripper.close_delay, gripper_nominal.close_delay),
        (gripper.close_time, gripper_nominal.close_time),
        (gripper.squeeze_time, gripper_nominal.squeeze_time),
    ]:
        assert speed * shortened == pytest.approx(0.25 * nominal)  # metres travelled [m]
    # what does not belong to the grasp stays: the lift, the carry, the opening after an abort
    assert (arm.lift_time, arm.carry_time, arm.positioning_time) == (
        arm_nominal.lift_time,
        arm_nominal.carry_time,
        arm_nominal.positioning_time,
    )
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
    faster = {"joint_bandwidth": 2.0, "max_joint_speed": 1.9, "balance_floor": 0.65}
    p = control(reference={"cruise_speed": speed}, above_design_speed=faster)
    assert (p.arm.joint_bandwidth, p.arm.max_joint_speed, p.gripper.balance_floor) == (2.0, 1.9, 0.65)
    assert p.arm.joint_gains().bandwidth == 2.0 and p.arm.clik_gains().max_joint_speed == 1.9
    # nothing else moves
    assert p.arm.model_dump() == shipped["arm"] | {"joint_bandwidth": 2.0, "max_joint_speed": 1.9}
    assert p.gripper.model_dump() == shipped["gripper"] | {"balance_floor": 0.65}
    assert p.above_design_speed.model_dump() == faster
