"""Arm controller node: the arm's reference of each mission phase (iauv_control.arm_reference: the
trajectory generator of eqs 21-23 and the CLIK of eqs 30-31) and the seven joint PIDs (eq 32,
iauv_control.joint_control). The object's pose comes from perception/object_pose through the
navigation's dead-reckoned vehicle pose (navigation/odom_local, which a GPS fix never moves) and the
arm's forward kinematics (iauv_control.object_track).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, JointState
from std_msgs.msg import String

from iauv_control.arm_reference import ArmMotion, ArmReference, ArmTarget
from iauv_control.clik import Clik, ClikGains, quaternion_error
from iauv_control.grasp_targets import GraspGeometry, grasp_geometry
from iauv_control.joint_control import JointPid, JointPidGains
from iauv_control.object_track import ObjectTrack
from iauv_control.robot_model import ARM_JOINTS, RobotModel
from iauv_control.ros_support import (
    LATCHED,
    RELIABLE,
    SENSOR,
    declare_defaults,
    load_defaults,
    plan_contacts,
    run_node,
    se3_of,
    stamp_ns,
    to_stamp,
    vector_of,
)
from iauv_control.tick_sync import TickSynchronizer
from iauv_msgs.msg import ArmState, GraspPlan, MissionPhase, PoseEstimateStatus


def pose_into(target: object, placement: pin.SE3) -> None:
    target.position.x, target.position.y, target.position.z = (float(v) for v in placement.translation)
    o = target.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in pin.Quaternion(placement.rotation).coeffs())


def clik_gains(a: dict) -> ClikGains:
    """ClikGains (eqs 30-31) from the arm parameters."""
    return ClikGains(
        float(a["clik_position_gain"]),
        float(a["clik_orientation_gain"]),
        float(a["clik_damping"]),
        float(a["null_space_gain"]),
        float(a["max_joint_speed"]),
        float(a["joint_limit_gain"]),
    )


def arm_motion(a: dict) -> ArmMotion:
    """ArmMotion from the arm parameters, validated."""
    rest = np.asarray(a["rest"], dtype=float)
    watch, carry = np.asarray(a["watch_position"], dtype=float), np.asarray(a["carry_position"], dtype=float)
    if rest.shape != (7,) or watch.shape != (3,) or carry.shape != (3,):
        raise ValueError("arm.rest needs 7 joint angles, arm.watch_position and arm.carry_position 3 coordinates")
    times = {
        k: float(a[k])
        for k in ("tracking_time", "positioning_time", "descend_time", "lift_time", "carry_time", "abort_time")
    }
    if any(not t > 0.0 for t in times.values()):
        raise ValueError(f"arm trajectory times must be positive: {times}")
    return ArmMotion(
        rest=rest,
        watch_position=watch,
        carry_position=carry,
        grasp_station=float(a["grasp_station"]),
        **times,
        lift_height=float(a["lift_height"]),
        safety_height=float(a["safety_height"]),
    )


class ArmControllerNode(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("arm_controller", namespace="iauv", **node_options)
        defaults = load_defaults("iauv_control", "control")
        p = declare_defaults(
            self,
            {k: defaults[k] for k in ("control_period", "wait_for_phase", "odometry_topic", "arm")}
            | {"gripper": {"fingertip_radius": defaults["gripper"]["fingertip_radius"]}},
        )
        a = p["arm"]
        self.period = float(p["control_period"])
        self.fingertip_radius = float(p["gripper"]["fingertip_radius"])
        self.motion = arm_motion(a)
        self.clik_gains = clik_gains(a)
        self.pid = JointPid(
            JointPidGains(
                float(a["joint_bandwidth"]),
                float(a["joint_damping_ratio"]),
                float(a["joint_integral_ratio"]),
                float(a["joint_integral_limit"]),
                float(a["armature"]),
                tuple(float(v) for v in a["joint_inertia_floor"]),
            ),
            np.asarray(a["effort_limit"], dtype=float),
            self.period,
        )
        self.inertia_feedforward = bool(a["inertia_feedforward"])
        self.last_qdot_ref: np.ndarray | None = None
        self.sync = TickSynchronizer(["navigation"] + (["phase"] if bool(p["wait_for_phase"]) else []))
        self.posed: set[int] = set()  # stamps whose pose came before its status
        self.valid_status: set[int] = set()  # stamps whose valid status came before its pose
        self.robot: RobotModel | None = None
        self.reference: ArmReference | None = None
        self.joints: dict[int, JointState] = {}
        self.odometry: dict[int, Odometry] = {}
        self.phase = MissionPhase.IDLE
        self.phase_start = 0.0
        self.track = ObjectTrack()
        self.plan: tuple[np.ndarray, np.ndarray] | None = None
        self.grasp: GraspGeometry | None = None
        self.command_pub = self.create_publisher(JointState, "arm/command", RELIABLE)
        self.state_pub = self.create_publisher(ArmState, "control/arm_state", RELIABLE)
        self.create_subscription(String, "robot_description", self.on_description, LATCHED)
        self.create_subscription(GraspPlan, "grasp/plan_object", self.on_plan, LATCHED)
        self.create_subscription(Odometry, str(p["odometry_topic"]), self.on_odometry, RELIABLE)
        self.create_subscription(MissionPhase, "mission/phase", self.on_phase, RELIABLE)
        self.create_subscription(PoseWithCovarianceStamped, "perception/object_pose", self.on_pose, RELIABLE)
        self.create_subscription(PoseEstimateStatus, "perception/status", self.on_status, RELIABLE)
        self.create_subscription(CameraInfo, "camera/camera_info", self.on_camera, SENSOR)
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    # -- inputs ----------------------------------------------------------------------------------
    def on_description(self, message: String) -> None:
        self.robot = RobotModel(message.data)
        clik = Clik(self.robot, self.clik_gains, "palm")
        self.reference = ArmReference(self.robot, clik, self.motion, self.period)
        self.answer()

    def on_plan(self, message: GraspPlan) -> None:
        self.plan = plan_contacts(message)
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
        self.sync.note("phase", stamp)
        self.answer()

    def on_camera(self, message: CameraInfo) -> None:
        self.sync.require("perception", stamp_ns(message.header.stamp))

    def on_status(self, message: PoseEstimateStatus) -> None:
        stamp = stamp_ns(message.header.stamp)
        if not message.valid or stamp in self.posed:
            self.perception_in(stamp)
        else:
            self.valid_status.add(stamp)

    def perception_in(self, stamp: int) -> None:
        """A valid status comes with a pose, published first but not always handled first: the tick's
        perception is complete once both are in."""
        self.posed.discard(stamp)
        self.valid_status.discard(stamp)
        self.sync.note("perception", stamp)
        self.answer()

    def on_pose(self, message: PoseWithCovarianceStamped) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.take_pose(stamp, message)
        if stamp in self.valid_status:
            self.perception_in(stamp)
        else:
            self.posed.add(stamp)

    def take_pose(self, stamp: int, message: PoseWithCovarianceStamped) -> None:
        if self.robot is None or self.phase in (MissionPhase.GRASPING, MissionPhase.LIFTING, MissionPhase.COMPLETED):
            return
        joints, odometry = self.joints.get(stamp), self.odometry.get(stamp)
        if joints is None or odometry is None:
            return
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        world_from_base = se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation)
        camera = world_from_base * self.robot.placement_in_base(q, "camera_optical")
        covariance = np.asarray(message.pose.covariance, dtype=float).reshape(6, 6)
        self.track.update(
            stamp * 1e-9, camera, se3_of(message.pose.pose.position, message.pose.pose.orientation), covariance
        )

    def on_tick(self, message: JointState) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.joints[stamp] = message
        self.sync.start_tick(stamp)
        self.answer()

    # -- control ---------------------------------------------------------------------------------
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
        rates = dict(zip(joints.name, joints.velocity, strict=True))
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        qdot = np.array([rates[n] for n in ARM_JOINTS])
        t = odometry.twist.twist
        target = self.reference.update(
            tick * 1e-9,
            self.phase,
            self.phase_start,
            q,
            se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation),
            np.concatenate([vector_of(t.linear), vector_of(t.angular)]),
            self.track.pose,
            self.grasp,
        )
        mass = self.robot.mass_matrix(q)[np.ix_(self.robot.arm_v, self.robot.arm_v)]
        feedforward = None
        if self.inertia_feedforward and self.last_qdot_ref is not None:
            feedforward = (mass + np.eye(7) * self.pid.gains.armature) @ (
                (target.qdot - self.last_qdot_ref) / self.period
            )
        self.last_qdot_ref = target.qdot
        error = self.robot.arm_positions(target.q) - self.robot.arm_positions(q)
        effort = self.pid.effort(np.diag(mass), error, target.qdot - qdot, feedforward)
        command = JointState(name=list(ARM_JOINTS), effort=[float(e) for e in effort])
        command.header.stamp = to_stamp(tick)
        self.command_pub.publish(command)
        self.publish_state(tick, q, target)

    def publish_state(self, tick: int, q: np.ndarray, target: ArmTarget) -> None:
        flange_ref = target.flange
        measured = self.robot.placement(q, "arm_flange")
        state = ArmState()
        state.header.stamp, state.header.frame_id = to_stamp(tick), "arm_base"
        pose_into(state.flange_reference, flange_ref)
        pose_into(state.flange_measured, measured)
        v = state.flange_velocity_reference
        v.linear.x, v.linear.y, v.linear.z = (float(x) for x in target.flange_twist[:3])
        v.angular.x, v.angular.y, v.angular.z = (float(x) for x in target.flange_twist[3:])
        state.joint_reference = [float(x) for x in self.robot.arm_positions(target.q)]
        state.joint_position = [float(x) for x in self.robot.arm_positions(q)]
        state.manipulability = self.robot.manipulability(q)
        state.position_error = float(np.linalg.norm(flange_ref.translation - measured.translation))
        state.orientation_error = float(2.0 * np.linalg.norm(quaternion_error(flange_ref.rotation, measured.rotation)))
        self.state_pub.publish(state)


def main(args: list[str] | None = None) -> None:
    run_node(ArmControllerNode, args)
