"""Arm controller node: the arm's reference of each mission phase (iauv_control.arm_reference: the
trajectory generator of eqs 21-23 and the CLIK of eqs 30-31) and the seven joint PIDs (eq 32,
iauv_control.joint_control). The object's pose comes from perception/object_pose through the
navigation's dead-reckoned vehicle pose (navigation/odom_local, which a GPS fix never moves) and the
arm's forward kinematics at the image's tick (iauv_control.object_track).
"""

from __future__ import annotations

import numpy as np
from iauv_common import contract
from iauv_common.contract import ARM_JOINTS
from iauv_common.parameter_files import package_defaults
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import se3_of, set_pose_from, set_xyz, to_stamp, twist_of
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import COMMAND, RELIABLE
from iauv_common.ros.spinning import run_node
from iauv_common.ros.ticked_node import Perception, PhaseState, Tick, TickedNode
from sensor_msgs.msg import JointState

from iauv_control.arm_reference import ArmReference, ArmTarget
from iauv_control.clik import Clik, quaternion_error
from iauv_control.config import ControlParameters
from iauv_control.grasp_targets import GraspGeometry, grasp_geometry
from iauv_control.joint_control import JointPid
from iauv_control.palm_correction import PalmCorrection
from iauv_control.track_observation import new_track, observe
from iauv_msgs.msg import ArmState


class ArmControllerNode(TickedNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("arm_controller", robot=True, plan=True, perception=True, **node_options)
        self.config = c = node_config(self, ControlParameters, package_defaults("iauv_control", "control"))
        self.period = c.control_period
        self.inertia_feedforward = c.arm.inertia_feedforward
        self.pid: JointPid | None = None
        self.reference: ArmReference | None = None
        self.grasp: GraspGeometry | None = None
        self.track = new_track(self.config.tracking)
        self.last_qdot_ref: np.ndarray | None = None
        self.command_pub = self.create_publisher(JointState, contract.ARM_COMMAND, COMMAND)
        self.state_pub = self.create_publisher(ArmState, contract.ARM_STATE, RELIABLE)
        self.start_ticking(odometry_topic=c.odometry_topic, phase=True, wait_for_phase=c.wait_for_phase)

    def on_robot(self, robot: RobotModel) -> None:
        a = self.config.arm
        self.pid = JointPid(a.joint_gains(), robot.arm_effort_limit, self.period)
        self.reference = ArmReference(
            robot,
            Clik(robot, a.clik_gains(), contract.PALM),
            a.motion(self.config.reference.grasp_time_scale()),
            self.period,
            PalmCorrection(a.palm_correction(), self.period),
        )
        self.grasp = None

    def on_plan(self, contacts: tuple[np.ndarray, np.ndarray]) -> None:
        self.grasp = None

    def on_restart(self, keep_through: int | None) -> None:
        super().on_restart(keep_through)
        self.track = new_track(self.config.tracking)
        self.last_qdot_ref = None
        if self.robot is not None:
            self.on_robot(self.robot)

    def on_perception(self, perception: Perception, phase: PhaseState) -> None:
        observe(self, self.track, perception, phase)

    def answer(self, tick: Tick) -> None:
        if tick.odometry is None:
            return
        robot = self.robot
        if self.grasp is None:
            self.grasp = grasp_geometry(*self.plan, robot.fingertip_radius, robot.fingers)
        joints = tick.joints
        rates = dict(zip(joints.name, joints.velocity, strict=True))
        q = robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        qdot = np.array([rates[n] for n in ARM_JOINTS])
        target = self.reference.update(
            tick.time,
            tick.phase.phase,
            tick.phase.start,
            q,
            se3_of(tick.odometry.pose.pose),
            twist_of(tick.odometry),
            self.track.pose,
            self.grasp,
        )
        mass = robot.mass_matrix(q)[np.ix_(robot.arm_v, robot.arm_v)]
        feedforward = None
        if self.inertia_feedforward and self.last_qdot_ref is not None:
            feedforward = (mass + np.eye(7) * self.pid.gains.armature) @ (
                (target.qdot - self.last_qdot_ref) / self.period
            )
        self.last_qdot_ref = target.qdot
        error = robot.arm_positions(target.q) - robot.arm_positions(q)
        effort = self.pid.effort(mass, error, target.qdot - qdot, feedforward)
        command = JointState(name=list(ARM_JOINTS), effort=[float(e) for e in effort])
        command.header.stamp = to_stamp(tick.stamp)
        self.command_pub.publish(command)
        self.off_path(lambda: self.publish_state(tick.stamp, q, target))

    def publish_state(self, stamp: int, q: np.ndarray, target: ArmTarget) -> None:
        robot = self.robot
        measured = robot.placement(q, contract.ARM_FLANGE)
        state = ArmState()
        state.header.stamp, state.header.frame_id = to_stamp(stamp), contract.ARM_BASE
        set_pose_from(state.flange_reference, target.flange)
        set_pose_from(state.flange_measured, measured)
        set_xyz(state.flange_velocity_reference.linear, target.flange_twist[:3])
        set_xyz(state.flange_velocity_reference.angular, target.flange_twist[3:])
        state.joint_reference = [float(x) for x in robot.arm_positions(target.q)]
        state.joint_position = [float(x) for x in robot.arm_positions(q)]
        state.manipulability = robot.manipulability(q)
        state.position_error = float(np.linalg.norm(target.flange.translation - measured.translation))
        state.orientation_error = float(
            2.0 * np.linalg.norm(quaternion_error(target.flange.rotation, measured.rotation))
        )
        self.state_pub.publish(state)


def main(args: list[str] | None = None) -> None:
    run_node(ArmControllerNode, args, "arm_controller")
