"""iauv_mission.config: the sequencer's settings checked against the controllers' they share."""

from __future__ import annotations

import pytest
from iauv_common.validation import ConfigurationError

from tests.support.configuration import sequencer


def test_a_balance_floor_at_or_below_the_grip_fraction_is_refused() -> None:
    """A finger whose balanced share is its floor presses floor x the grip: the sequencer, waiting for
    grip_fraction of the grip on every finger, would never start the lift."""
    with pytest.raises(ConfigurationError, match="balance_floor"):
        sequencer(gripper={"balance_floor": 0.6}, phases={"grip_fraction": 0.6})
    assert sequencer(gripper={"balance_floor": 0.65}, phases={"grip_fraction": 0.6}).gripper.balance_floor == 0.65
    assert sequencer(gripper={"balance_floor": 1.0}, phases={"grip_fraction": 1.0}).gripper.balance_floor == 1.0


def test_above_the_design_speed_the_balance_floor_that_applies_is_checked() -> None:
    """Faster than reference.grasp_design_speed the gripper takes above_design_speed's floor: that is
    the one the grip fraction must stay under."""
    with pytest.raises(ConfigurationError, match="balance_floor"):
        sequencer(
            reference={"cruise_speed": 0.4}, above_design_speed={"balance_floor": 0.6}, phases={"grip_fraction": 0.6}
        )
    at_design_speed = sequencer(
        reference={"cruise_speed": 0.25}, gripper={"balance_floor": 1.0}, above_design_speed={"balance_floor": 0.6}
    )
    assert at_design_speed.gripper.balance_floor == 1.0
