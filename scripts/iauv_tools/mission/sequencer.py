"""The mission's sequencer node: measures each tick and publishes mission/phase (iauv_tools.mission.phases).

It answers a tick like a controller (iauv_control.tick_sync): once the tick's joint_states, its
navigation estimate (the controllers' odometry_topic) and, on camera ticks, its pose-estimation status
are in. The gripper-object distance, the hand's alignment and the carried pose come from the
navigation, the arm's forward kinematics on robot_description and the object track; the grip from the
fingertip force sensors.
It never reads ground truth.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import PoseWithCovarianceStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, JointState
from std_msgs.msg import String

from iauv_control.grasp_targets import GraspGeometry, grasp_geometry
from iauv_control.object_track import ObjectTrack
from iauv_control.robot_model import FINGERS, RobotModel
from iauv_control.ros_support import (
    LATCHED,
    RELIABLE,
    SENSOR,
    plan_contacts,
    se3_of,
    stamp_ns,
    to_stamp,
    vector_of,
)
from iauv_control.tick_sync import TickSynchronizer
from iauv_msgs.msg import GraspPlan, MissionPhase, PoseEstimateStatus
from iauv_tools.mission.phases import (
    GRASPING,
    LIFTING,
    PHASES,
    Observation,
    PhaseMachine,
    PhaseSettings,
    hand_measures,
)


class Sequencer(Node):
    def __init__(
        self,
        settings: PhaseSettings,
        fingertip_radius: float,
        safety_height: float,
        force_setpoint: float,
        carry_position: np.ndarray,
        odometry_topic: str,
        **node_options: object,
    ) -> None:
        super().__init__("mission", namespace="iauv", **node_options)
        self.seen_sigma = settings.seen_sigma
        self.machine = PhaseMachine(settings)
        self.fingertip_radius = fingertip_radius
        self.safety_height = safety_height
        self.force_setpoint = force_setpoint
        self.carry_position = carry_position
        self.sync = TickSynchronizer(["navigation"])
        self.robot: RobotModel | None = None
        self.plan: tuple[np.ndarray, np.ndarray] | None = None
        self.grasp: GraspGeometry | None = None
        self.track = ObjectTrack()
        self.joints: dict[int, JointState] = {}
        self.odometry: dict[int, Odometry] = {}
        self.status: dict[int, bool] = {}
        self.precise: dict[int, bool] = {}
        self.posed: set[int] = set()  # stamps whose pose came before its status
        self.forces = {finger: 0.0 for finger in FINGERS}
        self.started = False
        self.start_requested = False
        self.failure: str | None = None
        self.sim_time = 0.0
        self.phase_pub = self.create_publisher(MissionPhase, "mission/phase", RELIABLE)
        self.create_subscription(String, "robot_description", self.on_description, LATCHED)
        self.create_subscription(GraspPlan, "grasp/plan_object", self.on_plan, LATCHED)
        self.create_subscription(Odometry, odometry_topic, self.on_odometry, RELIABLE)
        self.create_subscription(PoseEstimateStatus, "perception/status", self.on_status, RELIABLE)
        self.create_subscription(PoseWithCovarianceStamped, "perception/object_pose", self.on_pose, RELIABLE)
        self.create_subscription(CameraInfo, "camera/camera_info", self.on_camera, SENSOR)
        for finger in FINGERS:
            self.create_subscription(
                WrenchStamped, f"gripper/{finger}/wrench", lambda m, f=finger: self.on_wrench(f, m), SENSOR
            )
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    @property
    def ready(self) -> bool:
        return self.robot is not None and self.plan is not None

    def on_description(self, message: String) -> None:
        self.robot = RobotModel(message.data)

    def on_plan(self, message: GraspPlan) -> None:
        self.plan = plan_contacts(message)

    def on_odometry(self, message: Odometry) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.odometry[stamp] = message
        self.sync.note("navigation", stamp)
        self.answer()

    def on_camera(self, message: CameraInfo) -> None:
        self.sync.require("perception", stamp_ns(message.header.stamp))

    def on_status(self, message: PoseEstimateStatus) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.status[stamp] = bool(message.valid)
        if not message.valid or stamp in self.posed:
            self.perception_in(stamp)

    def perception_in(self, stamp: int) -> None:
        """A valid status comes with a pose, published first but not always handled first: the tick's
        perception is complete once both are in."""
        self.posed.discard(stamp)
        self.sync.note("perception", stamp)
        self.answer()

    def on_pose(self, message: PoseWithCovarianceStamped) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.take_pose(stamp, message)
        if self.status.get(stamp):
            self.perception_in(stamp)
        else:
            self.posed.add(stamp)

    def take_pose(self, stamp: int, message: PoseWithCovarianceStamped) -> None:
        if self.robot is None or self.machine.phase in (GRASPING, LIFTING):
            return
        joints, odometry = self.joints.get(stamp), self.odometry.get(stamp)
        if joints is None or odometry is None:
            return
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        camera = se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation) * self.robot.placement_in_base(
            q, "camera_optical"
        )
        covariance = np.asarray(message.pose.covariance, dtype=float).reshape(6, 6)
        self.track.update(
            stamp * 1e-9, camera, se3_of(message.pose.pose.position, message.pose.pose.orientation), covariance
        )
        self.precise[stamp] = float(np.sqrt(np.max(np.linalg.eigvalsh(covariance[:3, :3])))) <= self.seen_sigma

    def on_wrench(self, finger: str, message: WrenchStamped) -> None:
        self.forces[finger] = float(np.linalg.norm(vector_of(message.wrench.force)))

    def on_tick(self, message: JointState) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.joints[stamp] = message
        self.sync.start_tick(stamp)
        self.answer()

    def observe(self, tick: int, joints: JointState, odometry: Odometry) -> Observation:
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        world_from_base = se3_of(odometry.pose.pose.position, odometry.pose.pose.orientation)
        palm_base = self.robot.placement_in_base(q, "palm")
        palm = world_from_base * palm_base
        measures = None
        if self.track.pose is not None:
            if self.grasp is None and self.plan is not None:
                self.grasp = grasp_geometry(*self.plan, self.fingertip_radius, self.robot.fingers)
            measures = hand_measures(self.track.pose.actInv(palm), self.grasp, self.safety_height)
        pose_valid = self.status.get(tick)
        if pose_valid:  # "seen": a pose, and a precise one
            pose_valid = self.precise.get(tick, False)
        return Observation(
            time=tick * 1e-9,
            pose_valid=pose_valid,
            palm_to_object=measures and measures.distance,
            axis_angle=measures and measures.axis_angle,
            axis_offset=measures and measures.axis_offset,
            height_error=measures and measures.height_error,
            finger_forces=tuple(self.forces[f] for f in FINGERS),
            force_setpoint=self.force_setpoint,
            palm_to_carry=float(np.linalg.norm(palm_base.translation - self.carry_position)),
            failure=self.failure,
        )

    def answer(self) -> None:
        tick = self.sync.ready()
        if tick is None:
            return
        self.sync.answer(tick)
        joints, odometry = self.joints.get(tick), self.odometry.get(tick)
        horizon = tick - 2_000_000_000
        self.joints = {s: m for s, m in self.joints.items() if s >= horizon}
        self.odometry = {s: m for s, m in self.odometry.items() if s >= horizon}
        self.status = {s: v for s, v in self.status.items() if s >= horizon}
        self.precise = {s: v for s, v in self.precise.items() if s >= horizon}
        self.sim_time = tick * 1e-9
        if joints is None or odometry is None:
            return
        if self.start_requested and not self.started and self.ready:
            self.machine.start(self.sim_time)
            self.started = True
        if self.failure:
            self.machine.abort(self.sim_time, self.failure)
        if self.started:
            previous = self.machine.phase
            phase = self.machine.step(self.observe(tick, joints, odometry))
            if phase != previous:
                self.get_logger().info(
                    f"{self.sim_time:7.2f} s  {PHASES[previous]} -> {PHASES[phase]}: {self.machine.reason}"
                )
        message = MissionPhase(
            phase=self.machine.phase,
            name=PHASES[self.machine.phase],
            reason=self.machine.reason,
            transitions=self.machine.transitions,
        )
        message.header.stamp = to_stamp(tick)
        message.phase_start = to_stamp(round(self.machine.phase_start * 1e9))
        self.phase_pub.publish(message)
