"""The report's context (iauv_mission.report): a run's own parameters first (issue 12: the report read
the package default acceleration time, not the run's), then the packages' defaults; where the bag is;
what a bag lost of the mission's start or end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.parameter_files import merge
from iauv_mission.report import analysis_end_ns, bag_of, mission_context
from iauv_mission.report.metrics import (
    end_warnings,
    errors_in_camera,
    forward_speed_text,
    reference_minus_truth,
    start_warnings,
)
from iauv_mission.report.series import Trajectory

from iauv_tools.launch.mission_config import parameter_file
from tests.support import configuration


def test_a_runs_own_acceleration_time_and_speed_are_used(tmp_path: Path) -> None:
    control = merge(configuration.mission_config().parameters["control"], {"reference": {"acceleration_time": 7.5}})
    (tmp_path / "params").mkdir()
    (tmp_path / "params" / "control.yaml").write_text(parameter_file(control))
    (tmp_path / "mission.json").write_text(json.dumps({"speed": 0.1, "phase": "COMPLETED"}))
    context = mission_context(tmp_path, 0.3)
    assert context.acceleration_time == 7.5
    assert context.cruise_speed == 0.1 and context.outcome["phase"] == "COMPLETED"


def test_a_bag_folder_alone_is_reported_with_the_packages_defaults(tmp_path: Path) -> None:
    context = mission_context(tmp_path, 0.37)
    assert context.acceleration_time == configuration.control().reference.acceleration_time
    assert context.cruise_speed == configuration.control().reference.cruise_speed
    assert context.outcome == {}


def test_the_bag_is_found_in_a_mission_directory_or_is_the_directory(tmp_path: Path) -> None:
    (tmp_path / "bag").mkdir()
    (tmp_path / "bag" / "metadata.yaml").write_text("")
    assert bag_of(tmp_path) == tmp_path / "bag"
    assert bag_of(tmp_path / "bag") == tmp_path / "bag"
    with pytest.raises(FileNotFoundError, match="no bag"):
        bag_of(tmp_path / "bag" / "nothing")


def test_a_run_is_analysed_until_its_final_phase_plus_the_post_completion_time() -> None:
    """The bag of a mission ends when its processes stop, a little later or sooner from run to run; the
    metrics stop at a sim time fixed by the run (issue 17: same seed, same metrics)."""
    transitions = [{"time": 0.0, "phase": "NAVIGATION"}, {"time": 19.59, "phase": "COMPLETED"}]
    assert analysis_end_ns({"transitions": transitions, "post_completion_time": 5.0}) == 24_590_000_000
    aborted = [*transitions[:1], {"time": 8.0, "phase": "ABORTED"}, {"time": 1.0, "phase": "RESTART"}]
    assert analysis_end_ns({"transitions": aborted, "post_completion_time": 0.5}) == 8_500_000_000
    assert analysis_end_ns({"transitions": transitions}) is None  # a mission.json of before
    assert analysis_end_ns({"transitions": transitions[:1], "post_completion_time": 5.0}) is None


def test_a_mission_that_ended_before_cruising_says_so_instead_of_nan() -> None:
    short = {"cruise_speed": 0.25, "min_speed_after_acceleration": float("nan"), "min_speed_ratio": float("nan")}
    assert forward_speed_text(short) == "forward speed: the mission ended before the acceleration to 0.25 m/s did"
    cruising = {"cruise_speed": 0.25, "min_speed_after_acceleration": 0.24, "min_speed_ratio": 0.96}
    assert forward_speed_text(cruising) == "forward speed after the acceleration >= 0.240 m/s (96% of 0.25)"


def test_a_bag_that_lost_the_first_ticks_or_their_ground_truth_says_so() -> None:
    """A recorder once missed the first 0.52 s of joint_states and ground truth alike: the gap between
    the two was nil, and only the first tick's own time (tick 0 is at t = 0) shows it."""
    assert start_warnings(0, 0) == [] and start_warnings(10_000_000, 20_000_000) == []
    (lost_both,) = start_warnings(520_000_000, 520_000_000)
    assert "first tick (joint_states) is at 0.52 s, not 0" in lost_both
    (lost_truth,) = start_warnings(0, 300_000_000)
    assert lost_truth.startswith("ground truth starts at 0.30 s")


def straight_run(until: float, speed: float = 0.2) -> Trajectory:
    """A vehicle going along x at `speed` [m/s], sampled every 10 ms from 0 to `until` [s]."""
    time = np.arange(0.0, until + 1e-9, 0.01)
    n = len(time)
    position = np.column_stack([speed * time, np.zeros(n), np.zeros(n)])
    orientation = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    return Trajectory(time, position, orientation, np.tile([speed, 0.0, 0.0], (n, 1)), np.zeros((n, 3)))


def test_a_bag_that_lost_the_simulators_last_ticks_shows_no_pose_error_it_never_had() -> None:
    """One run of the reliability campaign (0.2 m/s) kept the stack's references to 24.40 s but the
    simulator's ground truth only to 23.98 s: its last pose set against 0.42 s of later references made
    an 8.4 cm x-error. Where the ground truth does not reach, nothing is compared, and the bag says so."""
    truth, reference = straight_run(23.98), straight_run(24.40)
    time, errors = reference_minus_truth(reference, truth)
    assert time[-1] == truth.time[-1] and np.max(np.abs(errors)) < 1e-12
    (lost,) = end_warnings(reference, truth)
    assert lost.startswith("ground truth ends 0.42 s before the stack's last reference")
    assert end_warnings(straight_run(24.40), straight_run(24.40)) == []
    assert end_warnings(straight_run(24.38), straight_run(24.40)) == []  # a tick or two at the very end


def test_a_pose_estimate_is_judged_in_the_camera_by_its_position_and_its_rotation() -> None:
    """errors_in_camera: the truth is the object seen from the true camera; an estimate 3 mm off along the
    camera's axis and turned 2 degrees about the object's own axis is 3 mm and 2 degrees off, wherever
    camera and object are in the world."""
    camera = pin.SE3(pin.exp3(np.array([0.3, -1.2, 0.5])), np.array([4.0, -2.0, -0.3]))
    obj = pin.SE3(pin.exp3(np.array([0.0, 0.0, 0.7])), np.array([5.0, -1.5, -0.6]))
    truth = camera.actInv(obj)
    turned = truth.rotation @ pin.exp3(np.array([0.0, 0.0, np.radians(2.0)]))
    estimate = pin.SE3(turned, truth.translation + np.array([0.0, 0.0, 0.003]))
    exact = pin.SE3ToXYZQUAT(truth)
    off = pin.SE3ToXYZQUAT(estimate)
    position, angle = errors_in_camera(
        [camera, camera], [obj, obj], np.array([exact[:3], off[:3]]), np.array([exact[3:], off[3:]])
    )
    assert position == pytest.approx([0.0, 0.003], abs=1e-12)
    assert angle == pytest.approx([0.0, np.radians(2.0)], abs=1e-9)
