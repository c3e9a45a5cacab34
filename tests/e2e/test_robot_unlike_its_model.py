"""A robot 10% heavier than its description says, its damping x1.5, in a 0.05 m/s current (issue 14's
acceptance; seed 1, noisy sensors, 0.25 m/s): the mission completes and the hand closes centred on the
object. Before the palm correction (iauv_control.palm_correction) this mission aborted in LIFTING
("grasp slipping"): the joint PIDs' lag left the hand closed 1 cm off the object's axis, the fingers'
pushes loaded their friction with 5-6 N of tangential force before the lift, and the heavier arm's lift
broke one contact (docs/results.md, "The lift")."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import PALM
from iauv_common.robot_model import RobotModel
from iauv_mission.report.series import load_series, rotation_matrix

from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CONFIG = """
mission: {post_completion_time: 0.5}
parameters:
  simulator:
    scenario:
      model_error: {mass: 1.1, damping: 1.5}
      current: [0.05, 0.0, 0.0]
"""


def palm_offset_from_the_axis(out: Path, at: float) -> float:
    """Horizontal distance [m] of the true palm (on the hand's axis) from the object's true axis at sim
    time `at` [s], from the bag's ground truth and joint_states."""
    series = load_series(out / "bag")
    robot = RobotModel(series.robot_description)
    k = int(np.searchsorted(series.joint_time, at))
    q = robot.configuration(dict(zip(series.joint_names, series.joint_positions[k], strict=True)))
    when = series.joint_time[k : k + 1]
    vehicle, obj = series.vehicle.at(when), series.object.at(when)
    palm = pin.SE3(rotation_matrix(vehicle.orientation[0]), vehicle.position[0]) * robot.placement_in_base(q, PALM)
    in_object = pin.SE3(rotation_matrix(obj.orientation[0]), obj.position[0]).actInv(palm.translation)
    return float(np.hypot(in_object[0], in_object[1]))


def test_a_heavier_more_damped_robot_in_a_current_completes_with_the_hand_centred(tmp_path: Path) -> None:
    config = tmp_path / "heavier.yaml"
    config.write_text(CONFIG)
    out = tmp_path / "mission"
    result = subprocess.run(
        [IAUV, "mission", "--sensors", "noisy", "--seed", "1", "--config", str(config), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert (out / "metrics.json").is_file(), result.stderr[-3000:]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["final_phase"] == "COMPLETED", (metrics["final_reason"], result.stderr[-3000:])
    assert metrics["grasp"]["held_at_end"] and metrics["grasp"]["lift_at_end"] >= 0.05
    transitions = json.loads((out / "mission.json").read_text())["transitions"]
    lifting = next(t["time"] for t in transitions if t["phase"] == "LIFTING")
    # The hand closed on the object's axis: within 3 mm of it (1 cm off before the correction).
    assert palm_offset_from_the_axis(out, lifting) < 0.003
