"""The generated URDF: arm kinematics against Table 2, the contract's frames, the gripper's geometry."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import ACTUATED_JOINTS, thruster_frame

from iauv_sim.config import Robot
from iauv_sim.description.urdf_builder import build_robot_description, dh_transform
from iauv_sim.physics.model import check_hydrodynamic_coefficients
from tests.support.configuration import robot_tree
from tests.support.physics import finger_closing_angles

CONTRACT_FRAMES = [
    "base_link",
    "base_link_frd",
    "arm_base",
    "arm_flange",
    "palm",
    "camera_optical",
    "finger_1_tip",
    "finger_2_tip",
    "finger_3_tip",
]


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot.model_validate(robot_tree())


@pytest.fixture(scope="module")
def pinocchio_model(robot: Robot) -> pin.Model:
    return pin.buildModelFromXML(build_robot_description(robot).urdf, pin.JointModelFreeFlyer())


def table2_forward_kinematics(robot: Robot, theta: np.ndarray) -> np.ndarray:
    """T_7^0 straight from Table 2: standard D-H with theta_2 offset by +pi/2 (eq 6)."""
    arm = robot.arm
    transform = np.eye(4)
    for k in range(7):
        transform = transform @ dh_transform(
            arm.dh_a[k], arm.dh_alpha[k], arm.dh_d[k], theta[k] + arm.dh_theta_offset[k]
        )
    return transform


def configuration(model: pin.Model, theta: np.ndarray) -> np.ndarray:
    q = pin.neutral(model)
    for k, value in enumerate(theta):
        q[model.joints[model.getJointId(f"arm_joint_{k + 1}")].idx_q] = value
    return q


def test_table2_offsets_are_those_of_the_paper(robot: Robot) -> None:
    arm = robot.arm
    assert arm.dh_d == [-0.05, 0.0, 0.15, 0.0, 0.15, 0.0, 0.7]
    assert arm.dh_theta_offset[1] == pytest.approx(math.pi / 2)
    assert [round(a / (math.pi / 2)) for a in arm.dh_alpha] == [1, 1, -1, 1, -1, 1, 0]


def test_arm_forward_kinematics_matches_table2(robot: Robot, pinocchio_model: pin.Model) -> None:
    data = pinocchio_model.createData()
    rng = np.random.default_rng(7)
    base, flange = pinocchio_model.getFrameId("arm_base"), pinocchio_model.getFrameId("arm_flange")
    for _ in range(200):
        theta = rng.uniform(-math.pi, math.pi, 7)
        pin.framesForwardKinematics(pinocchio_model, data, configuration(pinocchio_model, theta))
        relative = data.oMf[base].actInv(data.oMf[flange])
        expected = table2_forward_kinematics(robot, theta)
        assert np.abs(relative.translation - expected[:3, 3]).max() < 1e-9
        rotation_error = pin.log3(relative.rotation.T @ expected[:3, :3])
        assert np.linalg.norm(rotation_error) < 1e-9


def test_contract_frames_and_joints_exist(pinocchio_model: pin.Model) -> None:
    for frame in CONTRACT_FRAMES:
        assert pinocchio_model.existFrame(frame), frame
    names = [pinocchio_model.names[j] for j in range(2, pinocchio_model.njoints)]
    assert names == list(ACTUATED_JOINTS)
    assert pinocchio_model.nq == 7 + 13 and pinocchio_model.nv == 6 + 13


def test_zero_joint_angles_stretch_the_arm_along_x0(robot: Robot, pinocchio_model: pin.Model) -> None:
    data = pinocchio_model.createData()
    pin.framesForwardKinematics(pinocchio_model, data, configuration(pinocchio_model, np.zeros(7)))
    base = data.oMf[pinocchio_model.getFrameId("arm_base")]
    flange = data.oMf[pinocchio_model.getFrameId("arm_flange")]
    local = base.actInv(flange).translation
    assert local == pytest.approx([0.15 + 0.15 + 0.7, 0.0, -0.05], abs=1e-12)
    # x0 points down in base_link: q = 0 hangs the arm under the vehicle.
    assert base.rotation[:, 0] == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)


def test_fingertip_frames_are_rotated_45_degrees_from_the_second_phalanx(pinocchio_model: pin.Model) -> None:
    data = pinocchio_model.createData()
    pin.framesForwardKinematics(pinocchio_model, data, pin.neutral(pinocchio_model))
    for k in (1, 2, 3):
        distal = data.oMf[pinocchio_model.getFrameId(f"finger_{k}_distal")]
        tip = data.oMf[pinocchio_model.getFrameId(f"finger_{k}_tip")]
        relative = distal.actInv(tip)
        assert np.linalg.norm(relative.translation) < 1e-12
        assert float(np.dot(relative.rotation[:, 0], [1.0, 0.0, 0.0])) == pytest.approx(math.cos(math.pi / 4))
        assert relative.rotation[:, 2] == pytest.approx([0.0, 0.0, 1.0], abs=1e-12)


def test_finger_bases_form_an_equilateral_triangle_on_the_palm_rim(robot: Robot, pinocchio_model: pin.Model) -> None:
    data = pinocchio_model.createData()
    pin.framesForwardKinematics(pinocchio_model, data, pin.neutral(pinocchio_model))
    palm = data.oMf[pinocchio_model.getFrameId("palm")]
    bases = [palm.actInv(data.oMf[pinocchio_model.getFrameId(f"finger_{k}_base")]).translation for k in (1, 2, 3)]
    radius = robot.gripper.hand_radius
    for point in bases:
        assert point[0] == pytest.approx(0.0, abs=1e-12)
        assert math.hypot(point[1], point[2]) == pytest.approx(radius)
    sides = [np.linalg.norm(bases[i] - bases[(i + 1) % 3]) for i in range(3)]
    assert sides == pytest.approx([radius * math.sqrt(3)] * 3)
    # The palm frame is the thumb's: z_d along the thumb's joint axis.
    thumb = palm.actInv(data.oMf[pinocchio_model.getFrameId("finger_1_base")])
    assert np.abs(thumb.rotation - np.eye(3)).max() < 1e-12


def test_positive_finger_angle_opens_the_finger(pinocchio_model: pin.Model) -> None:
    data = pinocchio_model.createData()
    q = pin.neutral(pinocchio_model)
    palm_id, tip_id = pinocchio_model.getFrameId("palm"), pinocchio_model.getFrameId("finger_2_distal")
    radii = []
    for angle in (-0.3, 0.0, 0.3):
        q[pinocchio_model.joints[pinocchio_model.getJointId("finger_2_joint_1")].idx_q] = angle
        pin.framesForwardKinematics(pinocchio_model, data, q)
        local = data.oMf[palm_id].actInv(data.oMf[tip_id]).translation
        radii.append(math.hypot(local[1], local[2]))
    assert radii[0] < radii[1] < radii[2]


def test_closing_angles_put_the_tip_on_the_object_within_the_joint_limits(robot: Robot) -> None:
    theta8, theta9 = finger_closing_angles(robot, 0.025)
    limits = robot.gripper.position_limit
    assert abs(theta8) <= limits[0] and abs(theta9) <= limits[1]


def test_d7_is_a_parameter_and_stale_coefficients_are_refused(robot: Robot) -> None:
    tree = robot_tree()
    tree["arm"]["dh_d"][6] = 0.3
    shorter = Robot.model_validate(tree)
    model = pin.buildModelFromXML(build_robot_description(shorter).urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    pin.framesForwardKinematics(model, data, configuration(model, np.zeros(7)))
    local = data.oMf[model.getFrameId("arm_base")].actInv(data.oMf[model.getFrameId("arm_flange")]).translation
    assert local[0] == pytest.approx(0.6)
    with pytest.raises(ValueError, match="tube.added_mass"):
        check_hydrodynamic_coefficients(shorter)


def test_each_thruster_has_a_frame_at_its_position_with_x_along_its_thrust(
    robot: Robot, pinocchio_model: pin.Model
) -> None:
    """The URDF's thruster_N frames, in the order of the thrust commands (docs/interfaces.md)."""
    data = pinocchio_model.createData()
    pin.framesForwardKinematics(pinocchio_model, data, pin.neutral(pinocchio_model))
    count = len(robot.thrusters.positions) // 3
    for k in range(count):
        placement = data.oMf[pinocchio_model.getFrameId(thruster_frame(k))]
        np.testing.assert_allclose(placement.translation, robot.thrusters.positions[3 * k : 3 * k + 3], atol=1e-12)
        direction = np.asarray(robot.thrusters.directions[3 * k : 3 * k + 3])
        np.testing.assert_allclose(placement.rotation[:, 0], direction / np.linalg.norm(direction), atol=1e-12)
        assert abs(np.linalg.det(placement.rotation) - 1.0) < 1e-12
    assert not pinocchio_model.existFrame(thruster_frame(count))
