"""The mission's phase machine: measured conditions held for a while, timeouts, aborts, success judged
in the world."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import Phase
from iauv_mission.phases import Observation, PhaseMachine, hand_measures

from iauv_control.grasp_targets import GraspGeometry, raised
from tests.support import configuration

NAVIGATION, TRACKING, POSITIONING = Phase.NAVIGATION, Phase.TRACKING, Phase.POSITIONING
GRASPING, LIFTING, COMPLETED, ABORTED = Phase.GRASPING, Phase.LIFTING, Phase.COMPLETED, Phase.ABORTED
SETTINGS = configuration.sequencer().phases

QUIET = Observation(
    time=0.0,
    frames_seen=(),
    palm_to_object=None,
    axis_angle=None,
    axis_offset=None,
    height_error=None,
    finger_forces=(0.0, 0.0, 0.0),
    grip_force=15.0,
    palm_to_carry=None,
    palm_height=-5.0,
    depth_error=0.0,
)
GRIPPED = (12.0, 11.0, 10.0)


def at(time: float, **changes: object) -> Observation:
    return dataclasses.replace(QUIET, time=time, **changes)


def started() -> PhaseMachine:
    machine = PhaseMachine(SETTINGS)
    assert machine.phase == Phase.IDLE
    machine.start(0.0)
    assert machine.phase == NAVIGATION
    return machine


def test_the_task_runs_through_its_phases_on_measured_conditions() -> None:
    m = started()
    m.step(at(1.0, frames_seen=(True,)))
    assert m.phase == NAVIGATION  # one frame is not enough
    m.step(at(1.1, frames_seen=(True,)))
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
        m.step(at(float(t), finger_forces=GRIPPED))
    assert m.phase == LIFTING
    for t in np.arange(5.0, 5.55, 0.01):
        m.step(at(float(t), finger_forces=GRIPPED, palm_to_carry=0.01, palm_height=-4.9))
    assert m.phase == COMPLETED
    assert "lifted 10 cm" in m.reason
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
    m.step(at(SETTINGS.timeouts["NAVIGATION"] + 1.0))
    assert m.phase == ABORTED and "navigation timed out" in m.reason


def test_losing_the_object_while_tracking_aborts_but_not_once_positioning() -> None:
    m = started()
    m.step(at(1.0, frames_seen=(True,)))
    m.step(at(1.1, frames_seen=(True,)))
    m.step(at(1.1 + SETTINGS.lost_time + 0.1, frames_seen=(False,)))
    assert m.phase == ABORTED and "lost" in m.reason
    m = started()
    m.step(at(1.0, frames_seen=(True,)))
    m.step(at(1.1, frames_seen=(True,)))
    m.step(at(1.2, palm_to_object=0.5))
    assert m.phase == POSITIONING
    m.step(at(6.0, frames_seen=(False,)))
    assert m.phase == POSITIONING  # the hand over the object hides it; the track holds its pose


def test_a_slipping_grasp_aborts_and_a_failure_aborts_at_once() -> None:
    m = started()
    m.enter(0.0, LIFTING, "test")
    for t in np.arange(0.0, SETTINGS.slip_time + 0.1, 0.01):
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


def test_two_frames_in_one_tick_count_as_two() -> None:
    m = started()
    m.step(at(1.0, frames_seen=(True, True)))
    assert m.phase == TRACKING
    m = started()
    m.step(at(1.0, frames_seen=(True, False)))
    m.step(at(1.1, frames_seen=(True,)))
    assert m.phase == NAVIGATION  # the second frame of the first tick broke the run


def carrying(palm_height: float) -> PhaseMachine:
    m = started()
    m.enter(0.0, GRASPING, "test")
    for t in np.arange(0.0, SETTINGS.grip_time + 0.05, 0.01):
        m.step(at(float(t), finger_forces=GRIPPED, palm_height=-5.0))
    assert m.phase == LIFTING
    for t in np.arange(1.0, 1.0 + SETTINGS.carried_time + 0.1, 0.01):
        m.step(at(float(t), finger_forces=GRIPPED, palm_to_carry=0.01, palm_height=palm_height))
    return m


def test_the_arm_in_its_carry_pose_completes_only_with_the_object_lifted_in_the_world() -> None:
    assert carrying(-5.0 + SETTINGS.lifted_height + 0.01).phase == COMPLETED
    # the vehicle sank while the arm lifted: in the world the object never left the floor
    assert carrying(-5.0 + SETTINGS.lifted_height / 2).phase == LIFTING


def test_a_vehicle_that_cannot_hold_its_depth_aborts_once_it_has_been_off_long_enough() -> None:
    m = started()
    off = SETTINGS.depth_tolerance * 1.5
    m.step(at(1.0, depth_error=off))
    m.step(at(1.0 + SETTINGS.depth_time / 2, depth_error=off))
    m.step(at(1.0 + SETTINGS.depth_time * 0.75, depth_error=0.0))  # back: the hold starts again
    m.step(at(1.0 + SETTINGS.depth_time * 1.1, depth_error=off))
    assert m.phase == NAVIGATION
    m.step(at(1.0 + SETTINGS.depth_time * 2.2, depth_error=-off))
    assert m.phase == ABORTED and "cannot hold its depth" in m.reason


def test_an_ended_mission_stays_ended() -> None:
    m = started()
    m.abort(1.0, "operator")
    m.abort(2.0, "again")
    m.step(at(3.0, frames_seen=(True, True)))
    assert m.phase == ABORTED and m.reason == "operator"
