"""The vehicle controller in the real simulator (ideal sensors, through the navigation filter): it holds
its pose for 30 s against a constant 0.1 m/s current, and with the arm's weight countered it starts
level."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.ros.qos import RELIABLE
from nav_msgs.msg import Odometry

from iauv_msgs.msg import MissionPhase
from tests.support.ros_harness import Recorder, harness, run_simulator, stamp_ns, wait_for
from tests.support.stack_harness import start_stack

pytestmark = pytest.mark.process

CURRENT = [0.1 / np.sqrt(2.0), 0.1 / np.sqrt(2.0), 0.0]  # 0.1 m/s from the quarter, across and along


def test_the_vehicle_holds_its_pose_for_30_s_against_a_0_1_m_s_current() -> None:
    with harness() as h:
        nodes = start_stack(h, MissionPhase.IDLE, simulator={"scenario.current": CURRENT})
        recorder = h.add(Recorder(h.context, {"ground_truth/odom": (Odometry, RELIABLE)}))
        assert wait_for(lambda: nodes["simulator"].count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(nodes["simulator"], 30.0, timeout=900.0)
        wait_for(lambda: False, timeout=0.5)
        truth = sorted(recorder.get("ground_truth/odom"), key=stamp_ns)
    start = truth[0].pose.pose
    origin = np.array([start.position.x, start.position.y, start.position.z])
    position_errors, angle_errors = [], []
    q0 = pin.Quaternion(start.orientation.w, start.orientation.x, start.orientation.y, start.orientation.z)
    for message in truth:
        p, q = message.pose.pose.position, message.pose.pose.orientation
        position_errors.append(np.array([p.x, p.y, p.z]) - origin)
        rotation = pin.Quaternion(q.w, q.x, q.y, q.z).toRotationMatrix()
        angle_errors.append(pin.log3(q0.toRotationMatrix().T @ rotation))
    position_errors, angle_errors = np.array(position_errors), np.array(angle_errors)
    late = np.array([stamp_ns(m) * 1e-9 >= 10.0 for m in truth])
    print(
        f"max |position error| {np.abs(position_errors).max(axis=0) * 100} cm, after 10 s "
        f"{np.abs(position_errors[late]).max(axis=0) * 100} cm; max |attitude error| "
        f"{np.degrees(np.abs(angle_errors).max(axis=0))} deg, after 10 s "
        f"{np.degrees(np.abs(angle_errors[late]).max(axis=0))} deg"
    )
    assert truth[-1].header.stamp.sec >= 29
    assert np.abs(position_errors).max() < 0.10  # the current pushes, the PID's integral brings it back
    assert np.abs(position_errors[late]).max() < 0.05
    # the start's transient: the arm's weight pitches the bow down until the integral takes it (5.3 deg)
    assert np.abs(angle_errors).max() < np.radians(6.0)
    assert np.abs(angle_errors[late]).max() < np.radians(1.0)


def test_with_the_arms_weight_countered_the_vehicle_starts_level() -> None:
    """vehicle.payload_feedforward through the node: the robot_description's <buoyancy> read, the arm's
    weight in water countered at every tick from joint_states. Without it the start pitches the bow
    down 5.3 deg (the test above); with it what remains is the thrusters' ramp from nothing."""
    with harness() as h:
        nodes = start_stack(h, MissionPhase.IDLE, control={"vehicle.payload_feedforward": True})
        recorder = h.add(Recorder(h.context, {"ground_truth/odom": (Odometry, RELIABLE)}))
        assert wait_for(lambda: nodes["simulator"].count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(nodes["simulator"], 5.0, timeout=600.0)
        wait_for(lambda: False, timeout=0.5)
        truth = sorted(recorder.get("ground_truth/odom"), key=stamp_ns)
    start = truth[0].pose.pose.orientation
    q0 = pin.Quaternion(start.w, start.x, start.y, start.z).toRotationMatrix()
    angles = []
    for message in truth:
        q = message.pose.pose.orientation
        angles.append(pin.log3(q0.T @ pin.Quaternion(q.w, q.x, q.y, q.z).toRotationMatrix()))
    print(f"max |attitude error| {np.degrees(np.abs(angles).max(axis=0))} deg over {len(truth)} ticks")
    assert truth[-1].header.stamp.sec >= 4
    assert np.abs(angles).max() < np.radians(1.5)
