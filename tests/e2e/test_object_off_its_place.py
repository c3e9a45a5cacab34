"""The object 0.1 m nearer the vehicle's path than the arm is laid out for (issue 15, target 4; seed 1,
noisy sensors, clear water, 0.25 m/s): the path moves sideways while the object is tracked
(iauv_control.path_offset) and the mission completes with the hand centred. Before the path offset this
mission aborted in LIFTING ("grasp slipping"): passing the object at 0.35 m bent the wrist to 2.8 rad,
the manipulability fell to 0.001 during the grasp, the flange swung 2.3 cm off its reference and the
hand closed 8.5 mm off the object's axis (docs/results.md, "Harder perception")."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from iauv_common.parameter_files import package_defaults
from iauv_mission.report.series import load_series

from tests.support.missions import palm_offset_from_the_axis, phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
PLACE = package_defaults("iauv_sim", "scenario")["scenario"]["object_position"]
REFERENCE = package_defaults("iauv_control", "control")["reference"]
NEARER = 0.1  # [m]
CONFIG = f"""
mission: {{post_completion_time: 0.5}}
parameters:
  simulator:
    scenario: {{object_position: [{PLACE[0]}, {PLACE[1] - NEARER}]}}
"""


def test_an_object_nearer_the_path_is_passed_at_the_arm_s_distance_and_grasped_centred(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG)
    metrics = run["metrics"]
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], run["stderr"][-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    grasping = phase_start(run["transitions"], "GRASPING")
    series = load_series(run["out"] / "bag")
    moved = series.reference.at(np.array([grasping])).position[0, 1]  # the path's y when the grasp begins
    expected = -(NEARER - REFERENCE["path_offset_deadband"])  # away from the object, less the deadband
    assert moved == pytest.approx(expected, abs=0.015)  # the object's estimate is good to about 1 cm there
    assert palm_offset_from_the_axis(run["out"], phase_start(run["transitions"], "LIFTING")) < 0.003
