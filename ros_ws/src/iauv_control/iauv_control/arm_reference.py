"""The arm's reference in each mission phase (section "Arm's reference trajectory generation and
control"), through the trajectory generator (eqs 21-23) and the CLIK (eqs 30-31) on the palm frame
(the flange, the paper's frame 7, follows through the fixed hand mount). Pure.

  IDLE, NAVIGATION   rest configuration (joint space)
  TRACKING           the palm to a watch point beside the bow, on the object's side, with the camera's
                     axis (the hand's axis) on the line to the object's estimated centre of mass
  POSITIONING        the hand over the object, aligned with its axis, at the safety height, timed to
                     arrive as the object passes the grasp station (a point well inside the arm's
                     workspace: arriving where the stretched arm only just reaches it would leave the
                     arm folding through its elbow singularity while it follows the object)
  GRASPING           the palm where the decoupling (eqs 28-29) of the planned contacts puts it
In both, the hand's roll about the object's axis is left to the arm (the plan, for an object symmetric
about its axis, turns with the hand).
  LIFTING            straight up by the lift height over the object's place, then to the carry pose
                     beside the bow
  COMPLETED          hold; ABORTED: back to rest (joint space)

Goals tied to the object move with the vehicle (the object rests in world), and their motion is fed
forward. From the grasp on, the CLIK's goal is the palm's reference moved by the integral of the
measured palm's error (iauv_control.palm_correction), which the joint PIDs' lag would otherwise leave
there. Poses are in arm_base (D-H frame <0>) unless named otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from iauv_common.contract import Phase
from iauv_common.robot_model import RobotModel
from numpy.typing import NDArray

from iauv_control.clik import Clik
from iauv_control.grasp_targets import GraspGeometry, raised, turn_about_z, turn_for_palm
from iauv_control.object_track import relative_twist_of_fixed_point
from iauv_control.palm_correction import PalmCorrection
from iauv_control.trajectory import PoseTrajectory, blend

Array = NDArray[np.float64]
JOINT_SPACE = (Phase.IDLE, Phase.NAVIGATION, Phase.ABORTED)
# Phases whose palm follows a goal at rest in the object's frame or holds it: the joints' lag there is
# steady and the correction takes it up; while tracking and positioning the hand sweeps across the
# workspace and the lag of each acceleration, integrated, would overshoot once the motion stops.
CORRECTED = (Phase.GRASPING, Phase.LIFTING, Phase.COMPLETED)


@dataclass(frozen=True)
class ArmMotion:
    rest: Array  # rest joint angles [rad]
    watch_position: Array  # palm in base_link while tracking [m]; y is taken on the object's side
    carry_position: Array  # palm in base_link at the end of the carry [m]
    grasp_station: float  # [m] base_link x of the object when the hand should arrive over it
    tracking_time: float  # blend durations [s]
    positioning_time: float  # the shortest positioning [s]
    descend_time: float
    lift_time: float
    carry_time: float
    abort_time: float
    lift_height: float  # [m] straight up before carrying
    safety_height: float  # [m] palm over its grasp pose while positioning


@dataclass(frozen=True)
class ArmTarget:
    q: Array  # full configuration with the arm's joint references [rad]
    qdot: Array  # arm joint velocity references [rad/s]
    flange: pin.SE3  # the flange's reference pose (arm_base)
    flange_twist: Array  # its [v; w] (arm_base axes) [m/s, rad/s]


def looking_along(axis: Array, current: Array) -> Array:
    """A palm rotation whose x axis is `axis`, with the y axis as close as possible to the current one."""
    x = axis / np.linalg.norm(axis)
    y = current[:, 1] - x * (current[:, 1] @ x)
    if np.linalg.norm(y) < 1e-6:
        y = current[:, 2] - x * (current[:, 2] @ x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


class ArmReference:
    """Phase by phase, the palm's goal, the blended trajectory towards it and the CLIK's joint references."""

    def __init__(
        self, robot: RobotModel, clik: Clik, motion: ArmMotion, period: float, correction: PalmCorrection
    ) -> None:
        self.robot, self.clik, self.motion, self.period = robot, clik, motion, period
        self.correction = correction
        self.q_ref: Array | None = None
        self.qdot_ref = np.zeros(7)
        self.palm_twist = np.zeros(6)
        self.trajectory: PoseTrajectory | None = None
        self.handled: int | None = None
        self.joint_start = np.asarray(motion.rest, dtype=float).copy()
        self.turned: GraspGeometry | None = None
        self.goal_fixed: pin.SE3 | None = None
        self.lift_stage = 0

    def arm_from_world(self, world_from_base: pin.SE3) -> pin.SE3:
        return (world_from_base * self.robot.base_to_arm).inverse()

    def watch_point(self, object_in_arm: Array) -> Array:
        """The tracking palm position in arm_base: watch_position with its y on the object's side."""
        base_to_arm = self.robot.base_to_arm
        object_in_base = base_to_arm.act(object_in_arm)
        watch = np.asarray(self.motion.watch_position, dtype=float).copy()
        watch[1] = abs(watch[1]) * (1.0 if object_in_base[1] >= 0.0 else -1.0)
        return base_to_arm.actInv(watch)

    def positioning_time(self, world_from_base: pin.SE3, base_twist: Array, world_from_object: pin.SE3) -> float:
        """Time until the object, coming at the vehicle's surge speed, passes the grasp station [s];
        at least positioning_time, at most ten times it."""
        ahead = float(world_from_base.actInv(world_from_object.translation)[0]) - self.motion.grasp_station
        shortest = self.motion.positioning_time
        return float(np.clip(ahead / max(float(base_twist[0]), 1e-3), shortest, 10.0 * shortest))

    def free_axis(self, phase: int, world_from_base: pin.SE3, palm_ref: pin.SE3) -> Array:
        """The axis (arm_base) about which the palm may turn freely: the camera's axis while tracking
        (only where it points matters), else the vertical, the axis of the object standing on the floor
        and of the cylinder carried upright. The arm has no joint about the hand's axis, so holding the
        hand's roll too would leave it unable to follow the object as the vehicle passes it."""
        if phase == Phase.TRACKING:
            return palm_ref.rotation[:, 0]
        return self.arm_from_world(world_from_base).rotation @ np.array([0.0, 0.0, 1.0])

    def frame(
        self, in_object: bool, world_from_base: pin.SE3, base_twist: Array, world_from_object: pin.SE3
    ) -> tuple[pin.SE3, Array, Array]:
        """The frame a trajectory runs in, as arm_base sees it: its placement, the angular velocity
        [rad/s] of the frame and the velocity [m/s] of its origin, both in arm_base axes. The object's
        frame rests in world, so in arm_base it moves with the vehicle; arm_base itself is still."""
        if not in_object:
            return pin.SE3.Identity(), np.zeros(3), np.zeros(3)
        placement = self.arm_from_world(world_from_base) * world_from_object
        twist = relative_twist_of_fixed_point(base_twist, self.robot.base_to_arm, placement.translation)
        return placement, twist[3:], twist[:3]

    @staticmethod
    def point_velocity(point: Array, origin: Array, omega: Array, origin_velocity: Array) -> Array:
        return origin_velocity + np.cross(omega, point - origin)

    def follow(
        self,
        now: float,
        goal: pin.SE3,
        in_object: bool,
        retarget: float | None,
        world_from_base: pin.SE3,
        base_twist: Array,
        world_from_object: pin.SE3,
        palm: pin.SE3,
    ) -> pin.SE3:
        """The palm's reference (arm_base) on the trajectory towards `goal`, a pose fixed in its frame
        (the object's or arm_base), starting a new blend from `palm` (the current reference) when
        `retarget` gives its duration; sets palm_twist. The blend of eqs 21-23 runs in the goal's frame,
        so that a goal on the object is reached on time however fast the vehicle passes it (blending
        towards a goal that moves in arm_base would lag behind it by the distance it moved)."""
        placement, omega, origin_velocity = self.frame(in_object, world_from_base, base_twist, world_from_object)
        origin = placement.translation
        if retarget is not None:
            relative = np.concatenate(
                [
                    self.palm_twist[:3] - self.point_velocity(palm.translation, origin, omega, origin_velocity),
                    self.palm_twist[3:] - omega,
                ]
            )
            start = placement.actInv(palm)
            rotation = placement.rotation.T
            if self.trajectory is None:
                self.trajectory = PoseTrajectory(start)
            self.trajectory.retarget(
                now, retarget, start, np.concatenate([rotation @ relative[:3], rotation @ relative[3:]])
            )
        pose, twist = self.trajectory.sample(now, goal, np.zeros(6))
        palm_ref = placement * pose
        self.palm_twist = np.concatenate(
            [
                placement.rotation @ twist[:3]
                + self.point_velocity(palm_ref.translation, origin, omega, origin_velocity),
                placement.rotation @ twist[3:] + omega,
            ]
        )
        return palm_ref

    def goal(
        self,
        now: float,
        phase: int,
        phase_start: float,
        world_from_base: pin.SE3,
        base_twist: Array,
        palm: pin.SE3,
        world_from_object: pin.SE3,
        grasp: GraspGeometry,
    ) -> tuple[pin.SE3, bool, float | None]:
        """This period's goal of the palm: the pose, whether it is in the object's frame (else in
        arm_base), and the duration of a new blend towards it when one starts now."""
        m = self.motion
        arm_from_world = self.arm_from_world(world_from_base)
        up = arm_from_world.rotation @ np.array([0.0, 0.0, 1.0])
        fresh = self.handled != phase
        if phase == Phase.TRACKING:
            target = arm_from_world.act(world_from_object.translation)
            watch = self.watch_point(target)
            return (
                pin.SE3(looking_along(target - watch, palm.rotation), watch),
                False,
                m.tracking_time if fresh else None,
            )
        if phase in (Phase.POSITIONING, Phase.GRASPING):
            # The object is symmetric about its axis and the arm has no joint about the hand's axis:
            # following the object as the vehicle passes it turns the hand about the object's axis, so
            # the planned grasp turns with the hand (and the closed hand turns the object with it,
            # spinning it on the floor about its axis).
            palm_in_object = world_from_object.actInv(arm_from_world.inverse() * palm)
            self.turned = turn_about_z(grasp, turn_for_palm(grasp, palm_in_object))
            if phase == Phase.POSITIONING:
                duration = self.positioning_time(world_from_base, base_twist, world_from_object) if fresh else None
                return raised(self.turned.palm, m.safety_height), True, duration
            return self.turned.palm, True, m.descend_time if fresh else None
        if phase == Phase.LIFTING:
            # First straight up where the object lay (in the world, not with the vehicle: dragging the
            # object along the floor would load the grip with the floor's friction), then to the carry
            # pose, which accelerates the lifted object to the vehicle's speed.
            if fresh:
                self.lift_stage = 0
                palm_in_object = world_from_object.actInv(arm_from_world.inverse() * palm)
                self.goal_fixed = pin.SE3(
                    palm_in_object.rotation, palm_in_object.translation + np.array([0.0, 0.0, m.lift_height])
                )
                return self.goal_fixed, True, m.lift_time
            if self.lift_stage == 0 and now - phase_start < m.lift_time:
                return self.goal_fixed, True, None
            duration = None
            if self.lift_stage == 0:
                self.lift_stage = 1
                carry = self.robot.base_to_arm.actInv(np.asarray(m.carry_position, dtype=float))
                self.goal_fixed = pin.SE3(looking_along(-up, palm.rotation), carry)
                duration = m.carry_time
            return self.goal_fixed, False, duration
        if fresh:  # COMPLETED: hold where the lift ended
            self.goal_fixed = palm
        return self.goal_fixed, False, 0.5 if fresh else None

    def joint_space(self, now: float, phase: int, phase_start: float, q_measured: Array) -> None:
        if self.handled != phase:
            self.joint_start = self.robot.arm_positions(self.q_ref) if self.handled is not None else self.motion.rest
            self.trajectory = None
        lam, lam_rate = blend(now - phase_start, self.motion.abort_time)
        rest = np.asarray(self.motion.rest, dtype=float)
        self.qdot_ref = lam_rate * (self.joint_start - rest)
        self.q_ref = self.robot.with_arm(q_measured, lam * self.joint_start + (1.0 - lam) * rest)

    def update(
        self,
        now: float,
        phase: int,
        phase_start: float,
        q_measured: Array,
        world_from_base: pin.SE3,
        base_twist: Array,
        world_from_object: pin.SE3 | None,
        grasp: GraspGeometry | None,
    ) -> ArmTarget:
        """The references of one control period.

        Args:
            now, phase_start: [s]; phase: MissionPhase value.
            q_measured: full configuration from the encoders [rad].
            world_from_base: the vehicle's pose estimate; base_twist: its [v; w] in base_link [m/s, rad/s].
            world_from_object: the object's estimated pose (None: not seen yet); grasp: the planned grasp.
        """
        if self.q_ref is None:
            self.q_ref = q_measured.copy()
        if phase in JOINT_SPACE or world_from_object is None or grasp is None:
            self.joint_space(now, phase, phase_start, q_measured)
            self.palm_twist = np.zeros(6)
            self.correction.reset()
            flange, flange_twist = self.robot.placement(self.q_ref, "arm_flange"), np.zeros(6)
        else:
            if self.trajectory is None:  # the first period in Cartesian space starts a blend
                self.handled = None
            # The reference's own palm: the CLIK's configuration without the correction it carries.
            corrected = self.robot.placement(self.q_ref, "palm")
            palm = pin.SE3(corrected.rotation, corrected.translation - self.correction.offset)
            goal, in_object, retarget = self.goal(
                now, phase, phase_start, world_from_base, base_twist, palm, world_from_object, grasp
            )
            palm_ref = self.follow(now, goal, in_object, retarget, world_from_base, base_twist, world_from_object, palm)
            if phase in CORRECTED:  # the joints' lag only: the CLIK's own error is its business (eq 30)
                self.correction.update(palm.translation, self.robot.placement(q_measured, "palm").translation)
            else:
                self.correction.reset()
            offset = self.correction.offset
            self.q_ref, self.qdot_ref, _, _ = self.clik.step(
                self.q_ref,
                pin.SE3(palm_ref.rotation, palm_ref.translation + offset),
                self.palm_twist,
                self.period,
                self.free_axis(phase, world_from_base, palm_ref),
            )
            flange = palm_ref * self.robot.flange_to_palm.inverse()
            lever = flange.translation - palm_ref.translation
            flange_twist = np.concatenate(
                [self.palm_twist[:3] + np.cross(self.palm_twist[3:], lever), self.palm_twist[3:]]
            )
        self.handled = phase
        return ArmTarget(self.q_ref.copy(), self.qdot_ref.copy(), flange, flange_twist)
