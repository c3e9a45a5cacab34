"""Above the paper's fastest speed (issue 15, target 2; seed 1, noisy sensors; docs/results.md, "Above
the paper's speed").

At 0.30 m/s the grasp takes no more of the vehicle's travel than at 0.25 m/s
(reference.grasp_design_speed) and the mission completes with the object lifted and held. Before, this
mission aborted in LIFTING ("grasp slipping"): the grasp lasted 2.8 s, the vehicle moved 0.84 m
meanwhile (0.65 m at 0.25 m/s), the lift began with the object 0.43 m behind the shoulder instead of
0.2 m, and following it there turned the wrist (joints 5 and 7 by 0.8 and 1 rad in 0.8 s) until the
hand pushed the object 5 cm aside and let go of it on the floor.

At 0.35 m/s, with the joint gains from each joint's own inertia (arm.joint_gain_inertia diagonal), the
hand aligned over the object only after 3.96 s of positioning, the wrist's reference at its speed
limit in 18% of those ticks, and the grasp slipped in the lift; with the gains from the whole M(q) it
aligns after 3.37 s, never at the limit. Above the design speed the arm now runs at 2 Hz and 1.9 rad/s,
the grip balanced and the palm coming over the object 0.09 m above its grasp pose instead of 0.05 m
(control.yaml's above_design_speed): it aligns after about 3 s.

Two failures of the 40-seed campaigns with the arm's own 1.5 Hz and 1.5 rad/s, each now a test: at
0.35 m/s seed 10 the hand followed the object 1.5-6 cm off its reference and the positioning timed
out; at 0.30 m/s seed 11 the hand came over the passing object 4-7 cm behind it, and an open finger,
its tip below the object's top (at the 0.05 m safety height), slid along its side and struck it at
45 N for one sample, past the 20 N limit, 1 s before the grasp.

At 0.45 m/s seed 7 (a failure of the 40-seed campaign at c9891a3) the approach's blends took their 3 s
as at 0.25 m/s: the object passed the grasp station 2.1 s into the positioning, the hand followed it
past the shoulder, and the shoulder roll (joint 1) stopped at its 3.05 rad limit 3 s into the
positioning, which timed out. The approach's durations now shrink with the speed as the grasp's do.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from iauv_mission.report.series import load_series

from iauv_tools.campaign.success import shortfalls
from tests.support.missions import phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
SPEED = 0.3  # [m/s]
CONFIG = "mission: {post_completion_time: 0.5}\n"


def assert_succeeded(run: dict[str, Any]) -> None:
    """Success as a campaign judges it (iauv_tools.campaign.success)."""
    metrics = run["metrics"]
    missing = shortfalls(metrics["final_phase"], metrics)
    assert not missing, (missing, metrics["final_reason"], run["stderr"][-3000:])


def test_at_0_30_m_s_the_grasp_is_as_short_in_travel_as_at_0_25_and_the_object_is_lifted(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, speed=SPEED)
    assert_succeeded(run)
    grasping = phase_start(run["transitions"], "LIFTING") - phase_start(run["transitions"], "GRASPING")
    # 0.65 m at 0.25 m/s (2.6 s of grasp), 0.84 m here before the grasp was timed for the speed
    assert SPEED * grasping < 0.75, grasping


def test_at_0_35_m_s_the_hand_aligns_in_time_and_the_object_is_lifted(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, speed=0.35)
    assert_succeeded(run)
    positioning = phase_start(run["transitions"], "GRASPING") - phase_start(run["transitions"], "POSITIONING")
    assert positioning < 3.7, positioning  # 3.96 s with the diagonal's gains, 3.37 s with M(q)'s at 1.5 Hz


def test_at_0_35_m_s_seed_10_the_hand_aligns_in_time(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, seed=10, speed=0.35)
    assert_succeeded(run)
    positioning = phase_start(run["transitions"], "GRASPING") - phase_start(run["transitions"], "POSITIONING")
    assert positioning < 3.7, positioning  # timed out after 15 s at 1.5 Hz and 1.5 rad/s


def test_at_0_30_m_s_seed_11_no_finger_touches_the_object_before_the_grasp(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, seed=11, speed=SPEED)
    assert_succeeded(run)
    series = load_series(run["out"] / "bag")
    grasping = next(time for time, phase, _ in series.phases if phase == "GRASPING")
    before = series.finger_force[series.finger_force_time < grasping]  # ground-truth contacts [N]
    assert len(before) > 0 and not np.any(before > 0.0), np.max(before, initial=0.0)


def test_at_0_45_m_s_seed_7_the_hand_arrives_in_time_and_the_shoulder_roll_keeps_off_its_limit(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, seed=7, speed=0.45)
    assert_succeeded(run)
    positioning = phase_start(run["transitions"], "GRASPING") - phase_start(run["transitions"], "POSITIONING")
    assert positioning < 3.0, positioning  # never shorter than the 3 s blend before; 2.5 s measured
    series = load_series(run["out"] / "bag")
    after = series.joint_time >= next(time for time, phase, _ in series.phases if phase == "POSITIONING")
    shoulder_roll = series.joint_positions[after, series.joint_names.index("arm_joint_1")]
    assert np.max(np.abs(shoulder_roll)) < 2.8, np.max(np.abs(shoulder_roll))  # limit 3.05 rad; 2.22 measured
