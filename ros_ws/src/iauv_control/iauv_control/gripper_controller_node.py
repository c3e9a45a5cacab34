"""Gripper controller node: each finger's parallel force/position regulator (eqs 24-27,
iauv_control.finger_control) on the references of iauv_control.gripper_reference, reading the
fingertip force sensors gripper/finger_N/wrench. It answers each tick once the phase of the previous
tick is in (and the grasp plan and robot description are there)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from iauv_common import contract
from iauv_common.contract import FINGER_JOINTS, FINGERS
from iauv_common.parameter_files import package_defaults
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import to_stamp
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import COMMAND, RELIABLE
from iauv_common.ros.spinning import run_node
from iauv_common.ros.ticked_node import Tick, TickedNode
from sensor_msgs.msg import JointState

from iauv_control import finger_kinematics as fk
from iauv_control.config import ControlParameters
from iauv_control.finger_control import FingerForceController
from iauv_control.grip_balance import balanced_shares
from iauv_control.gripper_reference import FingerReference, GripperReference, contact_targets
from iauv_msgs.msg import FingerState, GripperState

HAND_AXIS = np.array([1.0, 0.0, 0.0])  # the palm frame's x axis (iauv_control.grasp_targets)


class GripperControllerNode(TickedNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("gripper_controller", robot=True, plan=True, wrenches=True, **node_options)
        self.config = config = node_config(self, ControlParameters, package_defaults("iauv_control", "control"))
        self.period = config.control_period
        # The phalanges' weight (30 g each) in base_link with the vehicle level.
        self.gravity = np.array([0.0, 0.0, -config.vehicle.gravity])
        self.controllers: list[FingerForceController] = []
        self.reference: GripperReference | None = None
        self.in_contact = [False] * len(FINGERS)
        self.command_pub = self.create_publisher(JointState, contract.GRIPPER_COMMAND, COMMAND)
        self.state_pub = self.create_publisher(GripperState, contract.GRIPPER_STATE, RELIABLE)
        self.start_ticking(phase=True, wait_for_phase=config.wait_for_phase)

    def on_robot(self, robot: RobotModel) -> None:
        gains = self.config.gripper.finger_gains(robot.finger_effort_limit)
        self.controllers = [FingerForceController(robot.fingers, gains) for _ in FINGERS]
        self.reference = None

    def on_plan(self, contacts: tuple[np.ndarray, np.ndarray]) -> None:
        self.reference = None

    def on_restart(self, keep_through: int | None) -> None:
        super().on_restart(keep_through)
        self.reference = None
        for controller in self.controllers:
            controller.reset()

    def answer(self, tick: Tick) -> None:
        robot, g = self.robot, self.config.gripper
        if self.reference is None:
            targets = contact_targets(*self.plan, robot.fingertip_radius, robot.fingers, g.reach_beyond)
            self.reference = GripperReference(
                g.motion(self.config.reference.grasp_time_scale()), robot.fingers, targets
            )
        joints = tick.joints
        positions = dict(zip(joints.name, joints.position, strict=True))
        rates = dict(zip(joints.name, joints.velocity, strict=True))
        q = robot.configuration(positions)
        v = np.zeros(robot.model.nv)
        for name in FINGER_JOINTS:
            v[robot.v_index[name]] = rates[name]
        mass = robot.mass_matrix(q)
        bias = robot.bias(q, v, self.gravity)
        references, setpoint = self.reference.update(tick.time, tick.phase.phase, tick.phase.start, self.in_contact)
        names = [[f"{finger}_joint_1", f"{finger}_joint_2"] for finger in FINGERS]
        angles = [np.array([positions[n] for n in pair]) for pair in names]
        setpoints = setpoint * self.shares(angles, references)
        efforts, fingers = [], []
        for k, finger in enumerate(FINGERS):
            index = [robot.v_index[n] for n in names[k]]
            angle_rates = np.array([rates[n] for n in names[k]])
            inertia = mass[np.ix_(index, index)] + np.eye(2) * g.armature
            # the sensed force, from the fingertip frame into frame 7 (a rotation about z)
            tip_angle = fk.fingertip_angle(angles[k], robot.fingers)
            sensed = pin.exp3(np.array([0.0, 0.0, tip_angle])) @ self.force_at(finger, tick.stamp)
            r = references[k]
            command = self.controllers[k].update(
                angles[k],
                angle_rates,
                inertia,
                bias[index],
                r.position,
                r.velocity,
                r.acceleration,
                np.array([np.cos(r.approach), np.sin(r.approach)]),
                float(setpoints[k]),
                sensed[:2],
                self.period,
            )
            self.in_contact[k] = command.in_contact
            efforts += [float(x) for x in command.torque]
            state = FingerState(
                name=finger,
                mode=FingerState.MODE_FORCE if command.in_contact and setpoint > 0 else FingerState.MODE_POSITION,
                force_setpoint=float(setpoints[k]),
                force_measured=command.force_measured,
                joint_torque=[float(x) for x in command.torque],
            )
            tip = fk.fingertip_position(angles[k], robot.fingers)
            state.tip_reference.x, state.tip_reference.y = float(r.position[0]), float(r.position[1])
            state.tip_position.x, state.tip_position.y = float(tip[0]), float(tip[1])
            fingers.append(state)
        message = JointState(name=list(FINGER_JOINTS), effort=efforts)
        message.header.stamp = to_stamp(tick.stamp)
        self.command_pub.publish(message)
        gripper_state = GripperState(fingers=fingers, force_limit=g.force_limit, grip_force=g.force_setpoint)
        gripper_state.header.stamp, gripper_state.header.frame_id = to_stamp(tick.stamp), contract.PALM
        self.off_path(lambda: self.state_pub.publish(gripper_state))

    def shares(self, angles: list[np.ndarray], references: list[FingerReference]) -> np.ndarray:
        """Each finger's share of the grip force (iauv_control.grip_balance) once all three touch."""
        floor = self.config.gripper.balance_floor
        if floor >= 1.0 or not all(self.in_contact):
            return np.ones(len(FINGERS))
        g = self.robot.fingers
        tips, approaches = [], []
        for base, finger_angles, r in zip(g.base_in_palm, angles, references, strict=True):
            tips.append(base.act(np.append(fk.fingertip_position(finger_angles, g), 0.0)))
            approaches.append(base.rotation @ np.array([np.cos(r.approach), np.sin(r.approach), 0.0]))
        shares = balanced_shares(np.array(tips), np.array(approaches), HAND_AXIS, floor)
        return np.ones(len(FINGERS)) if shares is None else shares


def main(args: list[str] | None = None) -> None:
    run_node(GripperControllerNode, args, "gripper_controller")
