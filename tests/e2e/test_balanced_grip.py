"""The grip's balance (iauv_control.grip_balance, gripper.balance_floor 0.65) on the mission that lost
its object with the paper's even grip (issue 15; seed 13, 0.30 m/s, noisy sensors): the hand closed
5.5 mm off the object's axis with the contacts 141/109/108 degrees apart, the even forces pushed the
object towards the widest gap, which grew to 167 degrees by the end of the carry with the palm 1.95 cm
off the axis, and the object tipped out of the hand 0.2 s after COMPLETED (docs/results.md, "The
grip's balance"). Balanced, the contacts stay where they closed and the object is held."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.support.missions import palm_offset_from_the_axis, phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CONFIG = """
mission: {post_completion_time: 1.0}
parameters: {control: {gripper: {balance_floor: 0.65}}}
"""


def test_a_balanced_grip_keeps_the_object_it_closed_on_off_its_axis(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, seed=13, speed=0.3)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    # 1.65-1.95 cm over the carry's last second with the even grip, 0.55-0.6 cm balanced (floor 0.5)
    completed = phase_start(run["transitions"], "COMPLETED")
    assert palm_offset_from_the_axis(run["out"], completed + 0.5) < 0.01
