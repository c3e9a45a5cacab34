"""A robot 10% heavier than its description says, its damping x1.5, in a 0.05 m/s current (issue 14's
acceptance; seed 1, noisy sensors, 0.25 m/s): the mission completes and the hand closes centred on the
object. Before the palm correction (iauv_control.palm_correction) this mission aborted in LIFTING
("grasp slipping"): the joint PIDs' lag left the hand closed 1 cm off the object's axis, the fingers'
pushes loaded their friction with 5-6 N of tangential force before the lift, and the heavier arm's lift
broke one contact (docs/results.md, "The lift")."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.support.missions import palm_offset_from_the_axis, phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CONFIG = """
mission: {post_completion_time: 0.5}
parameters:
  simulator:
    scenario:
      model_error: {mass: 1.1, damping: 1.5}
      current: [0.05, 0.0, 0.0]
"""


def test_a_heavier_more_damped_robot_in_a_current_completes_with_the_hand_centred(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    # The hand closed on the object's axis: within 3 mm of it (1 cm off before the correction).
    assert palm_offset_from_the_axis(run["out"], phase_start(run["transitions"], "LIFTING")) < 0.003
