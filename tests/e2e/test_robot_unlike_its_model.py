"""Missions in a world unlike the one the stack models (issue 14's acceptance; seed 1, noisy sensors, 0.25 m/s),
each of which completes: fingertip contact 20x as stiff as Table 6's (2e5 N/m, metal on a hard object, the
default of other engines), sensor stamps that are not tick stamps, actuators that act a control period after
the tick their commands answer, and a robot 10% heavier than its description says with its damping x1.5 in a
0.05 m/s current, where the hand also closes centred on the object. Before the palm correction
(iauv_control.palm_correction) this mission aborted in LIFTING ("grasp slipping"): the joint PIDs' lag left
the hand closed 1 cm off the object's axis, the fingers' pushes loaded their friction with 5-6 N of tangential
force before the lift, and the heavier arm's lift broke one contact (docs/results.md, "The lift")."""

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
# Every command acts one tick after the tick it answers, as in a free-running world whose stack answers
# late (simulator.actuation_delay; docs/interfaces.md, "Stepping").
LATE_ACTUATORS = """
mission: {post_completion_time: 0.5}
parameters:
  simulator: {actuation_delay: 1}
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


def test_actuators_a_period_late_leave_the_arm_on_its_references_and_the_mission_completes(tmp_path: Path) -> None:
    """With the joint PIDs' gains from each joint's own inertia (arm.joint_gain_inertia "diagonal") this
    mission aborted, positioning timed out: the pitch-plane joints oscillated at 7-10 Hz and the arm
    was 30-49 cm off its references from the navigation on (tests/control/test_joint_control.py)."""
    run = run_configured_mission(tmp_path, LATE_ACTUATORS)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    per_phase = metrics["arm"]["per_phase"]
    assert per_phase["POSITIONING"]["arm_position_error"]["rms"] < 0.05, per_phase
