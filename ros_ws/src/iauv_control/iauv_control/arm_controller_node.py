"""Arm controller node: the arm's reference of each mission phase (section "Arm's reference trajectory
generation and control"), the CLIK (eqs 30-31) and the seven joint PIDs (eq 32).

  IDLE, NAVIGATION   rest configuration (joint space)
  TRACKING           the camera's axis (the hand's axis) towards the object's estimated centre of mass
  POSITIONING        the hand over the object, aligned with its axis, at the safety height
  GRASPING           the palm where the decoupling (eqs 28-29) of the planned contacts puts it
  LIFTING            straight up by the lift height, then to the carry pose under the bow
  COMPLETED          hold; ABORTED: back to rest (joint space)
Goals are blended in with the trajectory generator of eqs 21-23; a goal tied to the object moves with
the vehicle, and its motion is fed forward. The object's pose comes from perception/object_pose through
the navigation's vehicle pose and the arm's forward kinematics (iauv_control.object_track).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, JointState
from std_msgs.msg import String

from iauv_control.clik import Clik, ClikGains, quaternion_error
from iauv_control.grasp_targets import GraspGeometry, grasp_geometry, raised, turn_about_z, turn_for_palm
from iauv_control.object_track import ObjectTrack, relative_twist_of_fixed_point
from iauv_control.robot_model import ARM_JOINTS, RobotModel
from iauv_control.ros_support import (
    LATCHED,
    RELIABLE,
    SENSOR,
    declare_defaults,
    load_defaults,
    quaternion_of,
    run_node,
    stamp_ns,
    to_stamp,
    vector_of,
)
from iauv_control.tick_sync import TickSynchronizer
from iauv_control.trajectory import PoseTrajectory, blend
from iauv_msgs.msg import ArmState, GraspPlan, MissionPhase, PoseEstimateStatus

JOINT_SPACE = (MissionPhase.IDLE, MissionPhase.NAVIGATION, MissionPhase.ABORTED)


def se3_of(position: object, orientation: object) -> pin.SE3:
    q = quaternion_of(orientation)
    return pin.SE3(pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix(), vector_of(position))


def pose_into(target: object, placement: pin.SE3) -> None:
    target.position.x, target.position.y, target.position.z = (float(v) for v in placement.translation)
    o = target.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in pin.Quaternion(placement.rotation).coeffs())


def looking_along(axis: np.ndarray, current: np.ndarray) -> np.ndarray:
    """A palm rotation whose x axis is `axis`, with the y axis as close as possible to the current one."""
    x = axis / np.linalg.norm(axis)
    y = current[:, 1] - x * (current[:, 1] @ x)
    if np.linalg.norm(y) < 1e-6:
        y = current[:, 2] - x * (current[:, 2] @ x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


class ArmControllerNode(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("arm_controller", namespace="iauv", **node_options)
        defaults = load_defaults("iauv_control", "control")
        p = declare_defaults(self, {k: defaults[k] for k in ("control_period", "wait_for_phase", "arm")}
                             | {"gripper": {"fingertip_radius": defaults["gripper"]["fingertip_radius"]}})
        a = p["arm"]
        self.period = float(p["control_period"])
        self.settings = a
        self.fingertip_radius = float(p["gripper"]["fingertip_radius"])
        self.rest = np.asarray(a["rest"], dtype=float)
        if self.rest.shape != (7,):
            raise ValueError("arm.rest needs 7 joint angles")
        self.clik_gains = ClikGains(float(a["clik_position_gain"]), float(a["clik_orientation_gain"]),
                                    float(a["clik_damping"]), float(a["null_space_gain"]), float(a["max_joint_speed"]),
                                    float(a["joint_limit_gain"]))
        self.effort_limit = np.asarray(a["effort_limit"], dtype=float)
        self.sync = TickSynchronizer(["navigation"] + (["phase"] if bool(p["wait_for_phase"]) else []))
        self.robot: RobotModel | None = None
        self.clik: Clik | None = None
        self.joints: dict[int, JointState] = {}
        self.odometry: dict[int, Odometry] = {}
        self.phase = MissionPhase.IDLE
        self.phase_start = 0.0
        self.phase_handled: int | None = None
        self.track = ObjectTrack()
        self.plan: tuple[np.ndarray, np.ndarray] | None = None
        self.grasp: GraspGeometry | None = None
        self.turned: GraspGeometry | None = None
        self.q_ref: np.ndarray | None = None
        self.qdot_ref = np.zeros(7)
        self.joint_start = self.rest.copy()
        self.integral = np.zeros(7)
        self.trajectory: PoseTrajectory | None = None
        self.goal_fixed: pin.SE3 | None = None
        self.palm_twist = np.zeros(6)
        self.lift_stage = 0
        self.command_pub = self.create_publisher(JointState, "arm/command", RELIABLE)
        self.state_pub = self.create_publisher(ArmState, "control/arm_state", RELIABLE)
        self.create_subscription(String, "robot_description", self.on_description, LATCHED)
        self.create_subscription(GraspPlan, "grasp/plan_object", self.on_plan, LATCHED)
        self.create_subscription(Odometry, "navigation/odom", self.on_odometry, RELIABLE)
        self.create_subscription(MissionPhase, "mission/phase", self.on_phase, RELIABLE)
        self.create_subscription(PoseWithCovarianceStamped, "perception/object_pose", self.on_pose, RELIABLE)
        self.create_subscription(PoseEstimateStatus, "perception/status", self.on_status, RELIABLE)
        self.create_subscription(CameraInfo, "camera/camera_info", self.on_camera, SENSOR)
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    # -- inputs ----------------------------------------------------------------------------------
    def on_description(self, message: String) -> None:
        self.robot = RobotModel(message.data)
        self.clik = Clik(self.robot, self.clik_gains)
        self.answer()

    def on_plan(self, message: GraspPlan) -> None:
        self.plan = (np.array([vector_of(c.position) for c in message.contacts]),
                     np.array([vector_of(c.normal) for c in message.contacts]))
        self.grasp = None
        self.answer()

    def on_odometry(self, message: Odometry) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.odometry[stamp] = message
        self.sync.note("navigation", stamp)
        self.answer()

    def on_phase(self, message: MissionPhase) -> None:
        stamp = stamp_ns(message.header.stamp)
        if message.phase != self.phase:
            self.phase = message.phase
            self.phase_start = stamp * 1e-9
            self.phase_handled = None
        self.sync.note("phase", stamp)
        self.answer()

    def on_camera(self, message: CameraInfo) -> None:
        self.sync.require("perception", stamp_ns(message.header.stamp))

    def on_status(self, message: PoseEstimateStatus) -> None:
        self.sync.note("perception", stamp_ns(message.header.stamp))
        self.answer()

    def on_pose(self, message: PoseWithCovarianceStamped) -> None:
        if self.robot is None or self.phase in (MissionPhase.GRASPING, MissionPhase.LIFTING, MissionPhase.COMPLETED):
            return
        stamp = stamp_ns(message.header.stamp)
        joints, odometry = self.joints.get(stamp), self.odometry.get(stamp)
        if joints is None or odometry is None:
            return
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        world_from_base = se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation)
        camera = world_from_base * self.robot.placement_in_base(q, "camera_optical")
        covariance = np.asarray(message.pose.covariance, dtype=float).reshape(6, 6)
        self.track.update(stamp * 1e-9, camera, se3_of(message.pose.pose.position, message.pose.pose.orientation), covariance)

    def on_tick(self, message: JointState) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.joints[stamp] = message
        self.sync.start_tick(stamp)
        self.answer()

    # -- goals -----------------------------------------------------------------------------------
    def arm_from_world(self, world_from_base: pin.SE3) -> pin.SE3:
        return (world_from_base * self.robot.base_to_arm).inverse()

    def object_goal(self, palm_in_object: pin.SE3, world_from_base: pin.SE3, base_twist: np.ndarray) -> tuple[pin.SE3, np.ndarray]:
        """A palm goal tied to the world-fixed object, in arm_base, and its velocity there."""
        goal = self.arm_from_world(world_from_base) * self.track.pose * palm_in_object
        return goal, relative_twist_of_fixed_point(base_twist, self.robot.base_to_arm, goal.translation)

    def retarget(self, now: float, duration: float, palm: pin.SE3) -> None:
        if self.trajectory is None:
            self.trajectory = PoseTrajectory(palm)
        self.trajectory.retarget(now, duration, palm, self.palm_twist)

    def goal(self, now: float, world_from_base: pin.SE3, base_twist: np.ndarray, palm: pin.SE3) -> tuple[pin.SE3, np.ndarray]:
        a = self.settings
        up = self.arm_from_world(world_from_base).rotation @ np.array([0.0, 0.0, 1.0])
        fresh = self.phase_handled != self.phase
        if self.phase == MissionPhase.TRACKING:
            if fresh:
                self.retarget(now, float(a["tracking_time"]), palm)
                self.goal_fixed = palm
            target = self.arm_from_world(world_from_base).act(self.track.pose.translation)
            return pin.SE3(looking_along(target - self.goal_fixed.translation, palm.rotation), self.goal_fixed.translation), np.zeros(6)
        if self.phase == MissionPhase.POSITIONING:
            if fresh:
                palm_in_object = self.track.pose.actInv(self.arm_from_world(world_from_base).inverse() * palm)
                self.turned = turn_about_z(self.grasp, turn_for_palm(self.grasp, palm_in_object))
                self.retarget(now, float(a["positioning_time"]), palm)
            return self.object_goal(raised(self.turned.palm, float(a["safety_height"])), world_from_base, base_twist)
        if self.phase == MissionPhase.GRASPING:
            if fresh:
                self.retarget(now, float(a["descend_time"]), palm)
            return self.object_goal(self.turned.palm, world_from_base, base_twist)
        if self.phase == MissionPhase.LIFTING:
            if fresh:
                self.lift_stage = 0
                self.retarget(now, float(a["lift_time"]), palm)
                self.goal_fixed = pin.SE3(palm.rotation, palm.translation + float(a["lift_height"]) * up)
            if self.lift_stage == 0 and now - self.phase_start >= float(a["lift_time"]):
                self.lift_stage = 1
                self.retarget(now, float(a["carry_time"]), palm)
                carry = self.robot.base_to_arm.actInv(np.asarray(a["carry_position"], dtype=float))
                self.goal_fixed = pin.SE3(looking_along(-up, palm.rotation), carry)
            return self.goal_fixed, np.zeros(6)
        if fresh:  # COMPLETED: hold where the lift ended
            self.retarget(now, 0.5, palm)
            self.goal_fixed = palm
        return self.goal_fixed, np.zeros(6)

    # -- control ---------------------------------------------------------------------------------
    def joint_space_reference(self, now: float, q_measured: np.ndarray) -> None:
        if self.phase_handled != self.phase:
            self.joint_start = self.robot.arm_positions(self.q_ref) if self.q_ref is not None else self.rest.copy()
            self.trajectory = None
        duration = float(self.settings["abort_time"])
        lam, lam_rate = blend(now - self.phase_start, duration)
        arm = lam * self.joint_start + (1.0 - lam) * self.rest
        self.qdot_ref = lam_rate * (self.joint_start - self.rest)
        self.q_ref = self.robot.with_arm(q_measured, arm)

    def answer(self) -> None:
        if self.robot is None or self.plan is None:
            return
        if self.grasp is None:
            self.grasp = grasp_geometry(*self.plan, self.fingertip_radius, self.robot.fingers)
        tick = self.sync.ready()
        if tick is None:
            return
        self.sync.answer(tick)
        joints, odometry = self.joints.get(tick), self.odometry.get(tick)
        self.joints = {s: m for s, m in self.joints.items() if s >= tick - 2_000_000_000}
        self.odometry = {s: m for s, m in self.odometry.items() if s >= tick - 2_000_000_000}
        if joints is None or odometry is None:
            return
        now = tick * 1e-9
        by_name = dict(zip(joints.name, joints.position, strict=True))
        rates = dict(zip(joints.name, joints.velocity, strict=True))
        q = self.robot.configuration(by_name)
        qdot = np.array([rates[n] for n in ARM_JOINTS])
        if self.q_ref is None:
            self.q_ref = q.copy()
        world_from_base = se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation)
        t = odometry.twist.twist
        base_twist = np.concatenate([vector_of(t.linear), vector_of(t.angular)])
        flange_to_palm = self.robot.flange_to_palm
        if self.phase in JOINT_SPACE or self.track.pose is None:
            self.joint_space_reference(now, q)
            palm_ref = self.robot.placement(self.q_ref, "palm")
            flange_ref = self.robot.placement(self.q_ref, "arm_flange")
            self.palm_twist = np.zeros(6)
        else:
            palm = self.robot.placement(self.q_ref, "palm")
            goal, goal_twist = self.goal(now, world_from_base, base_twist, palm)
            palm_ref, self.palm_twist = self.trajectory.sample(now, goal, goal_twist)
            flange_ref = palm_ref * flange_to_palm.inverse()
            lever = flange_ref.translation - palm_ref.translation
            flange_twist = np.concatenate([self.palm_twist[:3] + np.cross(self.palm_twist[3:], lever), self.palm_twist[3:]])
            self.q_ref, self.qdot_ref, _, _ = self.clik.step(self.q_ref, flange_ref, flange_twist, self.period)
        self.phase_handled = self.phase
        effort = self.joint_pid(q, qdot)
        command = JointState(name=list(ARM_JOINTS), effort=[float(e) for e in effort])
        command.header.stamp = to_stamp(tick)
        self.command_pub.publish(command)
        self.publish_state(tick, q, flange_ref)

    def joint_pid(self, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        """eq 32 with gains scaled by the joint-space inertia M_ii(q) plus the rotors' armature."""
        a = self.settings
        inertia = np.diag(self.robot.mass_matrix(q))[self.robot.arm_v] + float(a["armature"])
        omega = 2.0 * np.pi * float(a["joint_bandwidth"])
        kp = inertia * omega**2
        kd = 2.0 * float(a["joint_damping_ratio"]) * inertia * omega
        ki = float(a["joint_integral_ratio"]) * kp * omega
        error = self.robot.arm_positions(self.q_ref) - self.robot.arm_positions(q)
        limit = float(a["joint_integral_limit"])
        self.integral = np.clip(self.integral + error * self.period, -limit / ki, limit / ki)
        effort = kp * error + kd * (self.qdot_ref - qdot) + ki * self.integral
        return np.clip(effort, -self.effort_limit, self.effort_limit)

    def publish_state(self, tick: int, q: np.ndarray, flange_ref: pin.SE3) -> None:
        measured = self.robot.placement(q, "arm_flange")
        state = ArmState()
        state.header.stamp, state.header.frame_id = to_stamp(tick), "arm_base"
        pose_into(state.flange_reference, flange_ref)
        pose_into(state.flange_measured, measured)
        v = state.flange_velocity_reference
        v.linear.x, v.linear.y, v.linear.z = (float(x) for x in self.palm_twist[:3])
        v.angular.x, v.angular.y, v.angular.z = (float(x) for x in self.palm_twist[3:])
        state.joint_reference = [float(x) for x in self.robot.arm_positions(self.q_ref)]
        state.joint_position = [float(x) for x in self.robot.arm_positions(q)]
        state.manipulability = self.robot.manipulability(q)
        state.position_error = float(np.linalg.norm(flange_ref.translation - measured.translation))
        state.orientation_error = float(2.0 * np.linalg.norm(quaternion_error(flange_ref.rotation, measured.rotation)))
        self.state_pub.publish(state)


def main(args: list[str] | None = None) -> None:
    run_node(ArmControllerNode, args)
