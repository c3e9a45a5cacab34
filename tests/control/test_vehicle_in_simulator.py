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


def ground_truth(duration: float, timeout: float, **stack: dict[str, object]) -> list[Odometry]:
    """The stack (start_stack's overrides) holding the vehicle for `duration` s of sim time: the
    simulator's ground_truth/odom, in stamp order."""
    with harness() as h:
        nodes = start_stack(h, MissionPhase.IDLE, **stack)
        recorder = h.add(Recorder(h.context, {"ground_truth/odom": (Odometry, RELIABLE)}))
        assert wait_for(lambda: nodes["simulator"].count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(nodes["simulator"], duration, timeout=timeout)
        wait_for(lambda: False, timeout=0.5)
        return sorted(recorder.get("ground_truth/odom"), key=stamp_ns)


def errors_from_the_start(truth: list[Odometry]) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and attitude (rotation vector [rad]) of each sample off the first one."""
    start = truth[0].pose.pose
    origin = np.array([start.position.x, start.position.y, start.position.z])
    q0 = pin.Quaternion(start.orientation.w, start.orientation.x, start.orientation.y, start.orientation.z)
    position_errors, angle_errors = [], []
    for message in truth:
        p, q = message.pose.pose.position, message.pose.pose.orientation
        position_errors.append(np.array([p.x, p.y, p.z]) - origin)
        rotation = pin.Quaternion(q.w, q.x, q.y, q.z).toRotationMatrix()
        angle_errors.append(pin.log3(q0.toRotationMatrix().T @ rotation))
    return np.array(position_errors), np.array(angle_errors)


def test_the_vehicle_holds_its_pose_for_30_s_against_a_0_1_m_s_current() -> None:
    truth = ground_truth(30.0, 900.0, simulator={"scenario.current": CURRENT})
    position_errors, angle_errors = errors_from_the_start(truth)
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
    truth = ground_truth(5.0, 600.0, control={"vehicle.payload_feedforward": True})
    _, angles = errors_from_the_start(truth)
    print(f"max |attitude error| {np.degrees(np.abs(angles).max(axis=0))} deg over {len(truth)} ticks")
    assert truth[-1].header.stamp.sec >= 4
    assert np.abs(angles).max() < np.radians(1.5)
