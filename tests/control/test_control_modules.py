"""The controllers' algorithms: allocation, vehicle PID, CLIK, decoupling, trajectories, finger kinematics."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from iauv_control import finger_kinematics as fk
from iauv_control.clik import Clik, ClikGains, damped_inverse, null_space_projector, quaternion_error
from iauv_control.decoupling import palm_from_fingertips
from iauv_control.grasp_targets import grasp_geometry, turn_about_z, turn_for_palm
from iauv_control.pid import PidGains, VectorPid
from iauv_control.robot_model import FINGERS, RobotModel
from iauv_control.thruster_allocation import ThrusterAllocation
from iauv_control.tick_sync import TickSynchronizer
from iauv_control.trajectory import PoseTrajectory, SpeedProfile, blend
from iauv_control.vehicle_control import RestoringForces, VehicleState, kinematic_jacobian
from iauv_sim.description.urdf_builder import build_robot_description
from iauv_sim.parameters import load_config, load_parameter_file


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel(build_robot_description(load_config("iauv")["robot"]).urdf)


@pytest.fixture(scope="module")
def control() -> dict:
    from ament_index_python.packages import get_package_share_directory

    return load_parameter_file(f"{get_package_share_directory('iauv_control')}/config/control.yaml")


def test_allocation_inverts_the_configured_propeller_matrix(control: dict) -> None:
    thrusters = control["vehicle"]["thrusters"]
    allocation = ThrusterAllocation(thrusters["positions"], thrusters["directions"], thrusters["max_thrust"])
    assert allocation.h @ allocation.pseudo_inverse == pytest.approx(np.eye(6), abs=1e-12)
    thrust, saturated = allocation.allocate(np.array([10.0, 0.0, 5.0, 0.0, -3.0, 1.0]))
    assert not saturated and allocation.wrench(thrust) == pytest.approx([10.0, 0.0, 5.0, 0.0, -3.0, 1.0])


def test_allocation_saturates_keeping_the_wrench_direction(control: dict) -> None:
    thrusters = control["vehicle"]["thrusters"]
    allocation = ThrusterAllocation(thrusters["positions"], thrusters["directions"], thrusters["max_thrust"])
    wish = np.array([1000.0, 200.0, -500.0, 10.0, 80.0, -30.0])
    thrust, saturated = allocation.allocate(wish)
    assert saturated and np.max(np.abs(thrust)) == pytest.approx(thrusters["max_thrust"])
    produced = allocation.wrench(thrust)
    assert produced / np.linalg.norm(produced) == pytest.approx(wish / np.linalg.norm(wish))


def test_control_layout_matches_the_simulators_vehicle(control: dict) -> None:
    sim = load_config("iauv")["robot"]["thrusters"]
    mine = control["vehicle"]["thrusters"]
    assert mine["positions"] == sim["positions"] and mine["directions"] == sim["directions"]
    assert mine["max_thrust"] == sim["max_thrust"]


def test_pid_integral_is_bounded_and_stops_when_saturated() -> None:
    gains = PidGains(np.array([1.0]), np.array([1.0]), np.array([0.0]), np.array([2.0]), np.array([1.5]))
    pid = VectorPid(gains)
    for _ in range(1000):
        u = pid.update(np.array([10.0]), np.array([0.0]), 0.01)
    assert u == pytest.approx([2.0]) and abs(pid.integral[0]) <= 1.5 + 1e-12
    pid.reset()
    for _ in range(100):
        u = pid.update(np.array([0.1]), np.array([0.0]), 0.01)
    assert pid.integral[0] == pytest.approx(0.1)


def test_restoring_forces_of_a_level_vehicle_with_excess_buoyancy() -> None:
    restoring = RestoringForces(981.0, 990.81, np.zeros(3), np.array([0.0, 0.0, -0.02]))
    g = restoring.g(np.zeros(3))
    assert g[:3] == pytest.approx([0.0, 0.0, 9.81])  # buoyant: g(eta) points down in FRD... (W - B) < 0
    pitched = restoring.g(np.array([0.0, 0.2, 0.0]))
    assert pitched[4] == pytest.approx(0.02 * 990.81 * math.sin(0.2))  # -z_b B sin(theta): righting moment


def test_jacobian_maps_body_velocity_to_ned_rates() -> None:
    euler = np.array([0.1, -0.2, 0.7])
    jacobian = kinematic_jacobian(euler)
    assert jacobian[:3, :3] @ jacobian[:3, :3].T == pytest.approx(np.eye(3))
    # T(Theta) at zero roll and pitch is the identity
    assert kinematic_jacobian(np.array([0.0, 0.0, 1.0]))[3:, 3:] == pytest.approx(np.eye(3))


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


def random_arm(robot: RobotModel, rng: np.random.Generator) -> np.ndarray:
    q = robot.configuration({})
    return robot.with_arm(q, rng.uniform(-2.0, 2.0, 7))


def test_clik_converges_to_reachable_targets(robot: RobotModel) -> None:
    """Targets reached by configurations up to 0.4 rad per joint away from the start (tracking, not global IK)."""
    rng = np.random.default_rng(0)
    clik = Clik(robot, ClikGains(20.0, 20.0, 0.01, 0.0, 10.0, joint_limit=1.0))
    for _ in range(10):
        q = robot.with_arm(robot.configuration({}), rng.uniform(-1.5, 1.5, 7))
        goal = robot.placement(robot.with_arm(q, robot.arm_positions(q) + rng.uniform(-0.4, 0.4, 7)), "arm_flange")
        start = np.linalg.norm(goal.translation - robot.placement(q, "arm_flange").translation)
        for _ in range(3000):
            q, _, e_p, e_o = clik.step(q, goal, np.zeros(6), 0.01)
        assert np.linalg.norm(e_p) < 1e-6 * max(1.0, start) and np.linalg.norm(e_o) < 1e-6


def test_clik_stays_bounded_at_an_unreachable_target(robot: RobotModel) -> None:
    clik = Clik(robot, ClikGains(10.0, 10.0, 0.05, 0.0, 1.5))
    q = random_arm(robot, np.random.default_rng(1))
    goal = pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0]))  # far beyond the reach
    for _ in range(1000):
        q, qdot, _, _ = clik.step(q, goal, np.zeros(6), 0.01)
        assert np.all(np.isfinite(q)) and np.max(np.abs(qdot)) <= 1.5 + 1e-9


def test_null_space_term_does_not_change_the_task_velocity(robot: RobotModel) -> None:
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = random_arm(robot, rng)
        jacobian = robot.arm_jacobian(q)
        gains = ClikGains(5.0, 5.0, 0.0, 0.0, 1e3)
        with_null = Clik(robot, ClikGains(5.0, 5.0, 0.0, 100.0, 1e3, joint_limit=1.0))
        goal = robot.placement(robot.with_arm(q, robot.arm_positions(q) + 0.1), "arm_flange")
        qdot_a, _, _ = Clik(robot, gains).velocity(q, goal, np.zeros(6))
        qdot_b, _, _ = with_null.velocity(q, goal, np.zeros(6))
        assert np.linalg.norm(qdot_b - qdot_a) > 1e-4  # the secondary task does something
        assert jacobian @ qdot_b == pytest.approx(jacobian @ qdot_a, abs=1e-9)
        assert jacobian @ null_space_projector(jacobian) == pytest.approx(np.zeros((6, 7)), abs=1e-10)


def test_damped_inverse_and_quaternion_error() -> None:
    jacobian = np.random.default_rng(3).normal(size=(6, 7))
    assert jacobian @ damped_inverse(jacobian, 0.0) == pytest.approx(np.eye(6))
    rotation = pin.exp3(np.array([0.0, 0.0, 0.2]))
    assert quaternion_error(rotation, np.eye(3)) == pytest.approx([0.0, 0.0, math.sin(0.1)])


def finger_tips(robot: RobotModel, palm: pin.SE3, angles: np.ndarray) -> list[pin.SE3]:
    """Fingertip frames from a palm pose and finger joint angles, by the robot's own kinematics."""
    q = robot.configuration({f"{f}_joint_{k + 1}": angles[2 * i + k] for i, f in enumerate(FINGERS) for k in (0, 1)})
    model_palm = robot.placement_in_base(q, "palm")
    tips = [robot.placement_in_base(q, f"{f}_tip") for f in FINGERS]
    return [palm * model_palm.actInv(tip) for tip in tips]


@pytest.mark.parametrize("kind", ["open", "closed"])
def test_decoupling_recovers_the_palm_pose(robot: RobotModel, kind: str) -> None:
    rng = np.random.default_rng(4 if kind == "open" else 5)
    g = robot.fingers
    for _ in range(50):
        palm = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
        # open: the middle joints (frames 8) outside the hand's radius (theta8 > 0); closed: inside
        first = rng.uniform(0.1, 1.2, 3) if kind == "open" else rng.uniform(-1.2, -0.1, 3)
        angles = np.ravel(np.column_stack([first, rng.uniform(-1.5, 1.0, 3)]))
        tips = finger_tips(robot, palm, angles)
        recovered = palm_from_fingertips(tips, g)
        assert np.abs(recovered.translation - palm.translation).max() < 1e-9
        assert np.abs(recovered.rotation - palm.rotation).max() < 1e-9


def test_finger_kinematics_agree_with_the_urdf(robot: RobotModel) -> None:
    rng = np.random.default_rng(6)
    g = robot.fingers
    for _ in range(20):
        angles = rng.uniform(-1.0, 1.0, 2)
        q = robot.configuration({"finger_2_joint_1": angles[0], "finger_2_joint_2": angles[1]})
        base = robot.placement_in_base(q, "finger_2_base")
        tip = base.actInv(robot.placement_in_base(q, "finger_2_tip"))
        assert tip.translation[:2] == pytest.approx(fk.fingertip_position(angles, g), abs=1e-12)
        assert math.atan2(tip.rotation[1, 0], tip.rotation[0, 0]) == pytest.approx(fk.fingertip_angle(angles, g))
        assert fk.angles_for_tip_pose(tip.translation[:2], fk.fingertip_angle(angles, g), g) == pytest.approx(angles)
        step = 1e-7
        numeric = np.column_stack(
            [(fk.fingertip_position(angles + step * e, g) - fk.fingertip_position(angles, g)) / step for e in np.eye(2)]
        )
        assert fk.jacobian(angles, g) == pytest.approx(numeric, abs=1e-6)


def test_grasp_geometry_of_an_equilateral_cylinder_grasp(robot: RobotModel) -> None:
    g = robot.fingers
    angles = np.radians([10.0, 130.0, 250.0])
    normals = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)])
    positions = 0.025 * normals
    geometry = grasp_geometry(positions, normals, 0.0075, g)
    palm = geometry.palm
    assert palm.rotation[:, 0] == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)  # the hand points down the axis
    assert palm.translation[:2] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert palm.translation[2] > 0.03  # above the top of the 6 cm cylinder
    for tip, normal in zip(geometry.fingertips, normals[[0, 2, 1]], strict=True):
        assert tip.rotation[:, 0] == pytest.approx(-normal, abs=1e-12)  # approach into the object
    turned = turn_about_z(geometry, 0.4)
    assert turn_for_palm(geometry, turned.palm) == pytest.approx(0.4)


def test_blend_is_c2_from_one_to_zero() -> None:
    assert blend(0.0, 2.0) == (1.0, 0.0)
    assert blend(2.0, 2.0) == (0.0, 0.0)
    assert blend(1.0, 2.0)[0] == pytest.approx(0.5)


def test_trajectory_position_and_velocity_are_continuous_at_a_retarget() -> None:
    start = pin.SE3(np.eye(3), np.zeros(3))
    goal_a = pin.SE3(pin.exp3(np.array([0.0, 0.0, 1.0])), np.array([1.0, 0.0, 0.0]))
    goal_b = pin.SE3(pin.exp3(np.array([0.5, 0.0, 0.0])), np.array([0.0, 1.0, 0.5]))
    trajectory = PoseTrajectory(start)
    trajectory.retarget(0.0, 2.0, start, np.zeros(6))
    before, twist_before = trajectory.sample(0.8, goal_a, np.zeros(6))
    trajectory.retarget(0.8, 2.0, before, twist_before)
    after, twist_after = trajectory.sample(0.8, goal_b, np.zeros(6))
    assert after.translation == pytest.approx(before.translation, abs=1e-12)
    assert after.rotation == pytest.approx(before.rotation, abs=1e-12)
    assert twist_after == pytest.approx(twist_before, abs=1e-9)
    # and the motion reaches the new goal
    end, twist_end = trajectory.sample(2.8, goal_b, np.zeros(6))
    assert end.translation == pytest.approx(goal_b.translation) and np.linalg.norm(twist_end) < 1e-12


def test_trajectory_twist_is_the_derivative_of_its_pose() -> None:
    start = pin.SE3(pin.exp3(np.array([0.1, 0.2, 0.3])), np.array([0.1, 0.0, 0.2]))
    goal = pin.SE3(pin.exp3(np.array([0.0, -0.4, 1.0])), np.array([1.0, 0.5, -0.3]))
    goal_velocity = np.array([0.1, -0.05, 0.0, 0.0, 0.0, 0.2])

    def moving_goal(t: float) -> pin.SE3:
        return pin.SE3(pin.exp3(goal_velocity[3:] * t) @ goal.rotation, goal.translation + goal_velocity[:3] * t)

    trajectory = PoseTrajectory(start)
    trajectory.retarget(0.0, 2.0, start, np.array([0.2, 0.0, 0.0, 0.0, 0.3, 0.0]))
    for t in (0.3, 1.1, 1.7):
        pose, twist = trajectory.sample(t, moving_goal(t), goal_velocity)
        later, _ = trajectory.sample(t + 1e-6, moving_goal(t + 1e-6), goal_velocity)
        assert (later.translation - pose.translation) / 1e-6 == pytest.approx(twist[:3], abs=1e-5)
        assert pin.log3(later.rotation @ pose.rotation.T) / 1e-6 == pytest.approx(twist[3:], abs=1e-5)


def test_speed_profile_reaches_cruise_in_the_ramp_and_never_slows() -> None:
    profile = SpeedProfile(0.25, 5.0)
    profile.start(1.0)
    times = np.arange(0.0, 12.0, 0.01)
    samples = np.array([profile.sample(t) for t in times])
    assert samples[times < 1.0, 1] == pytest.approx(0.0)
    assert samples[times >= 6.0, 1] == pytest.approx(0.25)
    assert np.all(np.diff(samples[:, 1]) >= -1e-12)
    assert np.max(np.abs(np.diff(samples[:, 1]))) < 0.01 * 0.25  # continuous speed
    distance = np.cumsum(samples[:, 1]) * 0.01
    assert samples[-1, 0] == pytest.approx(distance[-1], abs=0.01)
    profile.stop(8.0)
    stopping = np.array([profile.sample(t) for t in np.arange(8.0, 14.0, 0.01)])
    assert stopping[0, 1] == pytest.approx(0.25) and stopping[-1, 1] == pytest.approx(0.0)
    assert np.all(np.diff(stopping[:, 0]) >= 0.0)


def test_tick_synchronizer_waits_for_every_input_of_the_tick() -> None:
    sync = TickSynchronizer(["navigation"])
    sync.require("pose", 10)  # the camera took a picture at tick 10
    sync.start_tick(10)
    assert sync.ready() is None
    sync.note("navigation", 10)
    assert sync.ready() is None
    sync.note("pose", 10)
    assert sync.ready() == 10
    sync.answer(10)
    assert sync.ready() is None
    sync.start_tick(20)
    sync.note("navigation", 20)
    assert sync.ready() == 20  # no picture at tick 20: no pose needed


def test_object_track_weights_estimates_by_their_covariance_and_restarts_after_rejections() -> None:
    from iauv_control.object_track import ObjectTrack

    track = ObjectTrack(position_drift=0.0, angle_drift=0.0)
    camera = pin.SE3.Identity()
    far = np.diag([0.02**2] * 3 + [0.01**2] * 3)
    near = np.diag([0.002**2] * 3 + [0.001**2] * 3)
    track.update(0.0, camera, pin.SE3(np.eye(3), np.array([1.0, 0.0, 0.0])), far)
    track.update(0.1, camera, pin.SE3(np.eye(3), np.array([1.01, 0.0, 0.0])), near)
    # the precise estimate dominates: weight 0.02^2 / (0.02^2 + 0.002^2) = 0.990
    assert track.pose.translation[0] == pytest.approx(1.0 + 0.01 * 0.02**2 / (0.02**2 + 0.002**2))
    for k in range(3):  # three precise estimates 5 cm away, far beyond the gate
        assert not track.update(0.2 + 0.1 * k, camera, pin.SE3(np.eye(3), np.array([1.06, 0.0, 0.0])), near)
    assert track.update(0.5, camera, pin.SE3(np.eye(3), np.array([1.06, 0.0, 0.0])), near)
    assert track.pose.translation[0] == pytest.approx(1.06) and track.restarts == 1
