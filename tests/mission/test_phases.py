"""The mission's phase machine: measured conditions held for a while, timeouts, aborts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from iauv_control.grasp_targets import GraspGeometry, raised
from iauv_tools.mission.phases import (
    ABORTED,
    COMPLETED,
    GRASPING,
    LIFTING,
    NAVIGATION,
    POSITIONING,
    TRACKING,
    Observation,
    PhaseMachine,
    PhaseSettings,
    hand_measures,
)

QUIET = Observation(
    time=0.0,
    pose_valid=None,
    palm_to_object=None,
    axis_angle=None,
    axis_offset=None,
    height_error=None,
    finger_forces=(0.0, 0.0, 0.0),
    force_setpoint=15.0,
    palm_to_carry=None,
)


def at(time: float, **changes: object) -> Observation:
    return dataclasses.replace(QUIET, time=time, **changes)


def started() -> PhaseMachine:
    machine = PhaseMachine(PhaseSettings())
    machine.start(0.0)
    assert machine.phase == NAVIGATION
    return machine


def test_the_task_runs_through_its_phases_on_measured_conditions() -> None:
    m = started()
    m.step(at(1.0, pose_valid=True))
    assert m.phase == NAVIGATION  # one frame is not enough
    m.step(at(1.1, pose_valid=True))
    assert m.phase == TRACKING
    m.step(at(2.0, palm_to_object=1.2))
    assert m.phase == TRACKING
    m.step(at(2.1, palm_to_object=0.9))
    assert m.phase == POSITIONING
    aligned = dict(axis_angle=0.05, axis_offset=0.005, height_error=0.01)
    for t in np.arange(3.0, 3.35, 0.01):
        m.step(at(float(t), **aligned))
    assert m.phase == GRASPING
    for t in np.arange(4.0, 4.35, 0.01):
        m.step(at(float(t), finger_forces=(12.0, 11.0, 10.0)))
    assert m.phase == LIFTING
    for t in np.arange(5.0, 5.55, 0.01):
        m.step(at(float(t), finger_forces=(12.0, 11.0, 10.0), palm_to_carry=0.01))
    assert m.phase == COMPLETED
    assert [p for _, p, _ in m.history] == [NAVIGATION, TRACKING, POSITIONING, GRASPING, LIFTING, COMPLETED]


def test_an_interrupted_condition_starts_its_hold_again() -> None:
    m = started()
    m.enter(0.0, POSITIONING, "test")
    aligned = dict(axis_angle=0.05, axis_offset=0.005, height_error=0.01)
    for t in np.arange(0.0, 0.25, 0.01):
        m.step(at(float(t), **aligned))
    m.step(at(0.25, axis_angle=0.5, axis_offset=0.005, height_error=0.01))
    for t in np.arange(0.26, 0.5, 0.01):
        m.step(at(float(t), **aligned))
    assert m.phase == POSITIONING


def test_each_phase_times_out_into_an_abort_with_the_reason() -> None:
    m = started()
    m.step(at(61.0))
    assert m.phase == ABORTED and "navigation timed out" in m.reason


def test_losing_the_object_while_tracking_aborts_but_not_once_positioning() -> None:
    m = started()
    m.step(at(1.0, pose_valid=True))
    m.step(at(1.1, pose_valid=True))
    m.step(at(4.5, pose_valid=False))
    assert m.phase == ABORTED and "lost" in m.reason
    m = started()
    m.step(at(1.0, pose_valid=True))
    m.step(at(1.1, pose_valid=True))
    m.step(at(1.2, palm_to_object=0.5))
    assert m.phase == POSITIONING
    m.step(at(6.0, pose_valid=False))
    assert m.phase == POSITIONING  # the hand over the object hides it; the track holds its pose


def test_a_slipping_grasp_aborts_and_a_failure_aborts_at_once() -> None:
    m = started()
    m.enter(0.0, LIFTING, "test")
    for t in np.arange(0.0, 0.6, 0.01):
        m.step(at(float(t), finger_forces=(12.0, 1.0, 12.0)))
    assert m.phase == ABORTED and "slipping" in m.reason
    m = started()
    m.step(at(0.5, failure="navigation exited with code 1"))
    assert m.phase == ABORTED and m.reason == "navigation exited with code 1"


def test_hand_measures_are_taken_against_the_raised_grasp_pose() -> None:
    down = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # x axis along -z
    palm = pin.SE3(down, np.array([0.01, 0.0, 0.05]))
    grasp = GraspGeometry(fingertips=[], palm=palm)
    over = raised(palm, 0.05)
    measures = hand_measures(pin.SE3(down, over.translation + np.array([0.003, 0.004, 0.01])), grasp, 0.05)
    assert measures.axis_angle == pytest.approx(0.0, abs=1e-9)
    assert measures.axis_offset == pytest.approx(0.005)
    assert measures.height_error == pytest.approx(0.01)
    assert measures.distance == pytest.approx(np.linalg.norm(over.translation + [0.003, 0.004, 0.01]))
