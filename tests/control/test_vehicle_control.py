"""iauv_control.vehicle_control: restoring forces (eq 34), the ENU/FLU to NED/FRD conversion, and the
feedforward of the arm's weight in water on the simulated vehicle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from iauv_common.contract import ARM_JOINTS
from iauv_common.geometry import quaternion_to_matrix, roll_pitch_yaw

from iauv_control.vehicle_control import RestoringForces, VehicleController, VehicleState
from tests.support.configuration import control, robot, robot_model
from tests.support.physics import at_rest, make_model


def test_restoring_forces_of_a_level_vehicle_with_excess_buoyancy() -> None:
    restoring = RestoringForces(981.0, 990.81, np.zeros(3), np.array([0.0, 0.0, -0.02]))
    g = restoring.g(np.zeros(3))
    assert g[:3] == pytest.approx([0.0, 0.0, 9.81])  # buoyant: (W - B) < 0, so g(eta) points down in FRD
    pitched = restoring.g(np.array([0.0, 0.2, 0.0]))
    assert pitched[4] == pytest.approx(0.02 * 990.81 * math.sin(0.2))  # -z_b B sin(theta): righting moment


def test_vehicle_state_converts_enu_flu_to_ned_frd() -> None:
    yaw = 0.3  # ENU yaw to the left = NED yaw to the right, negative
    state = VehicleState(
        np.array([1.0, 2.0, -3.0]),
        np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]),
        np.array([0.5, 0.1, 0.2]),
        np.array([0.0, 0.0, 0.4]),
    )
    eta, nu = state.ned()
    assert eta == pytest.approx([1.0, -2.0, 3.0, 0.0, 0.0, -yaw])
    assert nu == pytest.approx([0.5, -0.1, -0.2, 0.0, 0.0, -0.4])


def controller() -> VehicleController:
    v = control().vehicle
    return VehicleController(v.pid_gains(), v.restoring(), v.thrusters.allocation())


def test_the_payload_feedforward_asks_for_the_opposite_of_the_payloads_wrench_beside_g_eta() -> None:
    level = VehicleState(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.zeros(3))
    payload = np.array([1.0, -2.0, -66.5, 1.8, 44.1, -0.5])  # FLU, as RobotModel.payload_weight_in_water
    _, plain = controller().update(level, level, 0.01)
    _, countered = controller().update(level, level, 0.01, payload)
    assert countered - plain == pytest.approx(-payload)


def hold_still(feedforward: bool, duration: float = 3.0) -> np.ndarray:
    """The vehicle controller holding the simulated vehicle where it starts, on its true state, while a
    stub holds the arm at rest (the generalized forces that keep the initial configuration still on its
    joints, -M dv/dt with no input, and a PD): the vehicle's pitch at each 10 ms tick [rad]."""
    model = make_model()
    stack = robot_model()
    joints = dict(zip(ARM_JOINTS, control().arm.rest, strict=True))
    positions = np.array([joints.get(n, 0.0) for n in model.joint_names])
    model.set_state(at_rest(), positions, None, at_rest(np.array([50.0, 0.0, 0.0])))
    model.set_commands(np.zeros(6), np.zeros(13))
    joint_balance = -(model.core.mass_matrix() @ model.core.acceleration())[6:]
    q = stack.configuration(joints)
    gravity = np.array([0.0, 0.0, -robot().gravity])
    vehicle, start = controller(), model.vehicle_state()
    reference = VehicleState(start.position, start.orientation, np.zeros(3), np.zeros(3))
    pitch = []
    for _ in range(round(duration / 0.01)):
        s = model.vehicle_state()
        state = VehicleState(s.position, s.orientation, s.linear_velocity, s.angular_velocity)
        payload = stack.payload_weight_in_water(q, quaternion_to_matrix(s.orientation).T @ gravity)
        thrust, _ = vehicle.update(state, reference, 0.01, payload if feedforward else None)
        effort = joint_balance - 50.0 * (model.joint_positions() - positions) - 5.0 * model.joint_velocities()
        model.set_commands(thrust, effort)
        model.advance(0.01)
        pitch.append(roll_pitch_yaw(quaternion_to_matrix(model.vehicle_state().orientation))[1])
    return np.array(pitch)


def test_countering_the_arms_weight_keeps_the_vehicle_level_where_the_integral_lets_it_pitch() -> None:
    """Issue 15's start-up transient: the arm held out ahead (66.5 N and 44 N m in water) pitches the
    vehicle by 4.6 deg within 0.6 s, until the pitch integral has taken the moment up; countered from
    the joint positions, what remains is the first 0.2 s, while the thrusters and the drives ramp up
    from nothing (thrust_rate_limit 500 N/s), the same with and without: 1.1 deg at 0.2 s."""
    plain, countered = np.degrees(np.abs(hold_still(False))), np.degrees(np.abs(hold_still(True)))
    assert plain.max() > 3.0
    assert countered.max() < 0.3 * plain.max()
    assert countered.mean() < 0.2 * plain.mean()
    assert countered[50:].max() < 0.15 * plain[50:].max()  # from 0.5 s on: 0.44 against 4.6 deg
