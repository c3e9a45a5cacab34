"""iauv_common.robot_model: what the stack reads off the description beyond Pinocchio's model, here the
payload's weight in water against what the simulator applies to the vehicle."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import ARM_JOINTS
from iauv_common.geometry import quaternion_to_matrix, rotation_about
from iauv_common.robot_model import RobotModel

from iauv_sim.description.urdf_builder import build_robot_description
from iauv_sim.physics.model import RigidBodyState
from tests.support.configuration import control, robot, robot_model
from tests.support.physics import at_rest, make_model


def restoring_on_the_vehicle(orientation: np.ndarray, joints: dict[str, float]) -> np.ndarray:
    """The simulator's restoring generalized forces on the free-flyer (base_link, about its origin)
    with the robot at rest: M dv/dt with no thrust, no effort, no velocity and nothing touching."""
    model = make_model()
    far = at_rest(np.array([50.0, 0.0, 0.0]))  # the object out of reach
    vehicle = RigidBodyState(np.zeros(3), orientation, np.zeros(3), np.zeros(3))
    model.set_state(vehicle, np.array([joints.get(n, 0.0) for n in model.joint_names]), None, far)
    model.set_commands(np.zeros(6), np.zeros(13))
    assert not model.contacts()
    return (model.core.mass_matrix() @ model.core.acceleration())[:6]


def vehicle_own(orientation: np.ndarray, gravity_magnitude: float) -> np.ndarray:
    """The vehicle body's own weight (at base_link's origin, its CG) and buoyancy (at its CB) [N, N m]."""
    v = robot().vehicle
    gravity = quaternion_to_matrix(orientation).T @ np.array([0.0, 0.0, -gravity_magnitude])
    lift = -v.buoyancy_ratio * v.mass * gravity
    return np.concatenate([v.mass * gravity + lift, np.cross(np.asarray(v.centre_of_buoyancy), lift)])


@pytest.mark.parametrize("pose", ["rest", "reaching", "tilted"])
def test_the_payloads_weight_in_water_is_what_the_simulator_applies_to_the_vehicle_beside_its_own(pose: str) -> None:
    """The arm, hand and fingers weigh 9.2 kg and displace 2.3 l: the feedforward's wrench is the
    simulator's restoring force on the vehicle less the vehicle body's own, to round-off, at any
    configuration and attitude."""
    stack = robot_model()
    joints = dict(zip(ARM_JOINTS, control().arm.rest, strict=True))
    orientation = np.array([0.0, 0.0, 0.0, 1.0])
    if pose == "reaching":
        joints = dict(zip(ARM_JOINTS, [0.4, 0.9, -0.3, 1.1, 0.2, -0.6, 0.5], strict=True))
    if pose == "tilted":  # pitched 0.3 rad and rolled 0.2 rad: gravity no longer along base_link's z
        orientation = pin.Quaternion(rotation_about("y", 0.3) @ rotation_about("x", 0.2)).coeffs()
    q = stack.configuration(joints)
    gravity_magnitude = robot().gravity
    gravity = quaternion_to_matrix(orientation).T @ np.array([0.0, 0.0, -gravity_magnitude])
    simulated = restoring_on_the_vehicle(orientation, joints)
    payload = stack.payload_weight_in_water(q, gravity)
    assert payload == pytest.approx(simulated - vehicle_own(orientation, gravity_magnitude), abs=1e-9)
    assert np.linalg.norm(payload[:3]) == pytest.approx(66.55, abs=0.01)  # (9.21 kg - 2.34 l x 1025) g
    assert abs(payload[4]) > 20.0 or pose == "tilted"  # the arm held out ahead pitches the vehicle down


def test_a_description_without_buoyancy_gives_no_payload_weight_and_says_why() -> None:
    urdf = build_robot_description(robot()).urdf
    start, end = urdf.index("<buoyancy"), urdf.index("</buoyancy>") + len("</buoyancy>")
    stack = RobotModel(urdf[:start] + urdf[end:])
    assert stack.buoyancy is None
    with pytest.raises(ValueError, match="no <buoyancy> element"):
        stack.payload_weight_in_water(stack.configuration({}), np.array([0.0, 0.0, -9.81]))


def test_a_buoyancy_element_naming_a_link_the_description_lacks_is_refused() -> None:
    urdf = build_robot_description(robot()).urdf.replace('<link name="hand" volume', '<link name="claw" volume')
    with pytest.raises(ValueError, match="claw"):
        RobotModel(urdf)
