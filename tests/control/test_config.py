"""iauv_control.config: the settings the controllers' schema derives. The grasp's durations keep the
paper's speeds exactly as they were and shrink above the speed they are laid out for."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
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
