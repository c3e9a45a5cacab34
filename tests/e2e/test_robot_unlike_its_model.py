"""Missions in a world unlike the one the stack models (issue 14's acceptance; seed 1, noisy sensors,
0.25 m/s), each of which completes: fingertip contact 20x as stiff as Table 6's (2e5 N/m, metal on a hard
object, the default of other engines), sensor stamps that are not tick stamps, and a robot 10% heavier
than its description says with its damping x1.5 in a 0.05 m/s current, where the hand also closes centred
on the object. Before the palm correction (iauv_control.palm_correction) this mission aborted in LIFTING
("grasp slipping"): the joint PIDs' lag left the hand closed 1 cm off the object's axis, the fingers'
pushes loaded their friction with 5-6 N of tangential force before the lift, and the heavier arm's lift
broke one contact (docs/results.md, "The lift")."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.support.missions import palm_offset_from_the_axis, phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
STIFF_CONTACT = """
mission: {post_completion_time: 0.5}
parameters:
  simulator:
    robot:
      contact: {stiffness: 200000.0, bristle_stiffness: 200000.0}
"""
# Every sensor message but joint_states stamped 4 ms before its tick (docs/interfaces.md, "Ticks and stamps").
OFFSET_STAMPS = """
mission: {post_completion_time: 0.5}
parameters:
  simulator:
    sensors: {stamp_offset: 0.004}
"""
HEAVIER = """
mission: {post_completion_time: 0.5}
parameters:
  simulator:
    scenario:
      model_error: {mass: 1.1, damping: 1.5}
      current: [0.05, 0.0, 0.0]
"""


def test_a_heavier_more_damped_robot_in_a_current_completes_with_the_hand_centred(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, HEAVIER)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    # The hand closed on the object's axis: within 3 mm of it (1 cm off before the correction).
    assert palm_offset_from_the_axis(run["out"], phase_start(run["transitions"], "LIFTING")) < 0.003


def test_a_stiff_fingertip_contact_holds_the_object_within_the_force_limit(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, STIFF_CONTACT)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    grasp = metrics["grasp"]
    assert grasp["held_at_end"] and grasp["lift_at_end"] >= 0.05
    assert grasp["within_force_limit"] and max(grasp["finger_force_max"]) < grasp["force_limit"]


def test_sensor_stamps_before_the_tick_are_used_and_the_object_is_seen(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, OFFSET_STAMPS)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    # The images' stamps are never tick stamps here: had the stack waited for one, no pose would exist.
    assert metrics["perception"]["frames_with_pose"] > 0
