"""Gripper controller node: each finger's parallel force/position regulator (eqs 24-27) on its fingertip
reference (eqs 21-23), reading the fingertip force sensors gripper/finger_N/wrench.

Fingertip references, in each finger's frame 7: open until the grasp; during GRASPING, after
`close_delay` (the palm is coming down), a blend of `close_time` from open to the planned contacts
(the contacts of grasp/plan_object through the decoupling, eqs 28-29, so that they are where the palm
will put them); in contact the force action regulates the contact force to the setpoint, never
commanding beyond the force limit. The fingers touch with a light force until all three are in
contact, then squeeze to the setpoint together: a finger that touches first would otherwise push the
object away before the others arrive. ABORTED opens the hand.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from iauv_control import finger_kinematics as fk
from iauv_control.finger_control import FingerForceController, FingerGains
from iauv_control.grasp_targets import grasp_geometry
from iauv_control.robot_model import FINGER_JOINTS, FINGERS, RobotModel
from iauv_control.ros_support import (
    LATCHED,
    RELIABLE,
    SENSOR,
    declare_defaults,
    load_defaults,
    plan_contacts,
    run_node,
    stamp_ns,
    to_stamp,
    vector_of,
)
from iauv_control.tick_sync import TickSynchronizer
from iauv_control.trajectory import blend
from iauv_msgs.msg import FingerState, GraspPlan, GripperState, MissionPhase

CLOSED_PHASES = (MissionPhase.LIFTING, MissionPhase.COMPLETED)
GRAVITY = np.array([0.0, 0.0, -9.81])  # in base_link, the vehicle level (the phalanges weigh 30 g)


class GripperControllerNode(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("gripper_controller", namespace="iauv", **node_options)
        defaults = load_defaults("iauv_control", "control")
        p = declare_defaults(self, {k: defaults[k] for k in ("control_period", "wait_for_phase", "gripper")})
        g = p["gripper"]
        self.period = float(p["control_period"])
        self.settings = g
        self.gains = FingerGains(
            float(g["apparent_mass"]),
            float(g["stiffness"]),
            float(g["damping"]),
            float(g["force_proportional"]),
            float(g["force_integral"]),
            float(g["force_limit"]),
            float(g["contact_threshold"]),
            float(g["torque_limit"]),
        )
        if not 0.0 < float(g["force_setpoint"]) <= self.gains.force_limit:
            raise ValueError("gripper.force_setpoint must be in (0, force_limit]")
        if not 0.0 < float(g["touch_force"]) <= float(g["force_setpoint"]) or not float(g["squeeze_time"]) > 0.0:
            raise ValueError("gripper.touch_force must be in (0, force_setpoint] and gripper.squeeze_time positive")
        self.open_angles = np.asarray(g["open"], dtype=float)
        self.sync = TickSynchronizer(["phase"] if bool(p["wait_for_phase"]) else [])
        self.robot: RobotModel | None = None
        self.controllers: list[FingerForceController] = []
        self.plan: tuple[np.ndarray, np.ndarray] | None = None
        self.contact_targets: list[tuple[np.ndarray, float]] | None = None
        self.wrenches = {finger: np.zeros(3) for finger in FINGERS}
        self.joints: dict[int, JointState] = {}
        self.phase = MissionPhase.IDLE
        self.phase_start = 0.0
        self.release_from: list[np.ndarray] | None = None
        self.in_contact = [False] * 3
        self.all_in_contact_since: float | None = None
        self.last_targets: list[np.ndarray] | None = None
        self.command_pub = self.create_publisher(JointState, "gripper/command", RELIABLE)
        self.state_pub = self.create_publisher(GripperState, "control/gripper_state", RELIABLE)
        self.create_subscription(String, "robot_description", self.on_description, LATCHED)
        self.create_subscription(GraspPlan, "grasp/plan_object", self.on_plan, LATCHED)
        self.create_subscription(MissionPhase, "mission/phase", self.on_phase, RELIABLE)
        for finger in FINGERS:
            self.create_subscription(
                WrenchStamped, f"gripper/{finger}/wrench", lambda m, f=finger: self.on_wrench(f, m), SENSOR
            )
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    def on_description(self, message: String) -> None:
        self.robot = RobotModel(message.data)
        self.controllers = [FingerForceController(self.robot.fingers, self.gains) for _ in FINGERS]
        self.contact_targets = None
        self.answer()

    def on_plan(self, message: GraspPlan) -> None:
        self.plan = plan_contacts(message)
        self.contact_targets = None
        self.answer()

    def on_phase(self, message: MissionPhase) -> None:
        stamp = stamp_ns(message.header.stamp)
        if message.phase != self.phase:
            if message.phase == MissionPhase.ABORTED:
                self.release_from = self.last_targets
            self.phase = message.phase
            self.phase_start = stamp * 1e-9
        self.sync.note("phase", stamp)
        self.answer()

    def on_wrench(self, finger: str, message: WrenchStamped) -> None:
        self.wrenches[finger] = vector_of(message.wrench.force)

    def on_tick(self, message: JointState) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.joints[stamp] = message
        self.sync.start_tick(stamp)
        self.answer()

    def planned_contacts(self) -> list[tuple[np.ndarray, float]]:
        """Each finger's fingertip target in its frame 7: planar position and approach angle. The
        target lies reach_beyond past the planned contact, along the approach, so that every finger
        touches although the palm is a few millimetres off its planned pose; in contact the force
        regulator, not the position, sets how hard it presses."""
        g = self.robot.fingers
        geometry = grasp_geometry(*self.plan, float(self.settings["fingertip_radius"]), g)
        targets = []
        beyond = float(self.settings["reach_beyond"])
        for base, tip in zip(g.base_in_palm, geometry.fingertips, strict=True):
            local = base.actInv(geometry.palm.actInv(tip))
            angle = float(np.arctan2(local.rotation[1, 0], local.rotation[0, 0]))
            targets.append((local.translation[:2] + beyond * np.array([np.cos(angle), np.sin(angle)]), angle))
        return targets

    def references(self, now: float) -> tuple[list[tuple[np.ndarray, np.ndarray, np.ndarray]], list[float], float]:
        """Per finger (position, velocity, acceleration) references, approach angles, force setpoint."""
        g = self.robot.fingers
        open_position = fk.fingertip_position(self.open_angles, g)
        open_angle = fk.fingertip_angle(self.open_angles, g)
        elapsed = now - self.phase_start
        zero = np.zeros(2)
        if self.phase == MissionPhase.GRASPING or self.phase in CLOSED_PHASES:
            closing = float("inf") if self.phase in CLOSED_PHASES else elapsed - float(self.settings["close_delay"])
            lam, lam_rate = blend(closing, float(self.settings["close_time"]))
            references = [
                (lam * open_position + (1 - lam) * target, lam_rate * (open_position - target), zero)
                for target, _ in self.contact_targets
            ]
            angles = [angle for _, angle in self.contact_targets]
            return references, angles, self.grip_force(now)
        if self.phase == MissionPhase.ABORTED and self.release_from is not None:
            lam, lam_rate = blend(elapsed, float(self.settings["open_time"]))
            references = [
                (lam * start + (1 - lam) * open_position, lam_rate * (start - open_position), zero)
                for start in self.release_from
            ]
            return references, [open_angle] * 3, 0.0
        return [(open_position, zero, zero)] * 3, [open_angle] * 3, 0.0

    def grip_force(self, now: float) -> float:
        """The force setpoint [N]: the touch force until every finger is in contact, then a blend of
        squeeze_time up to force_setpoint (held from then on)."""
        g = self.settings
        touch, full = float(g["touch_force"]), float(g["force_setpoint"])
        if self.phase in CLOSED_PHASES:
            return full
        if not all(self.in_contact):
            self.all_in_contact_since = None
            return touch
        if self.all_in_contact_since is None:
            self.all_in_contact_since = now
        lam, _ = blend(now - self.all_in_contact_since, float(g["squeeze_time"]))
        return lam * touch + (1.0 - lam) * full

    def answer(self) -> None:
        if self.robot is None or self.plan is None:
            return
        if self.contact_targets is None:
            self.contact_targets = self.planned_contacts()
        tick = self.sync.ready()
        if tick is None:
            return
        self.sync.answer(tick)
        joints = self.joints.pop(tick, None)
        self.joints = {s: m for s, m in self.joints.items() if s > tick}
        if joints is None:
            return
        now = tick * 1e-9
        positions = dict(zip(joints.name, joints.position, strict=True))
        rates = dict(zip(joints.name, joints.velocity, strict=True))
        q = self.robot.configuration(positions)
        v = np.zeros(self.robot.model.nv)
        for name in FINGER_JOINTS:
            v[self.robot.v_index[name]] = rates[name]
        mass = self.robot.mass_matrix(q)
        bias = self.robot.bias(q, v, GRAVITY)
        references, angles, setpoint = self.references(now)
        self.last_targets = [r[0] for r in references]
        efforts, fingers = [], []
        for k, finger in enumerate(FINGERS):
            names = [f"{finger}_joint_1", f"{finger}_joint_2"]
            index = [self.robot.v_index[n] for n in names]
            angles_k = np.array([positions[n] for n in names])
            rates_k = np.array([rates[n] for n in names])
            inertia = mass[np.ix_(index, index)] + np.eye(2) * float(self.settings["armature"])
            # the sensed force, from the fingertip frame into frame 7 (a rotation about z)
            tip_angle = fk.fingertip_angle(angles_k, self.robot.fingers)
            sensed = pin.exp3(np.array([0.0, 0.0, tip_angle])) @ self.wrenches[finger]
            target, target_rate, target_acceleration = references[k]
            approach = np.array([np.cos(angles[k]), np.sin(angles[k])])
            command = self.controllers[k].update(
                angles_k,
                rates_k,
                inertia,
                bias[index],
                target,
                target_rate,
                target_acceleration,
                approach,
                setpoint,
                sensed[:2],
                self.period,
            )
            self.in_contact[k] = command.in_contact
            efforts += [float(x) for x in command.torque]
            fingers.append(
                FingerState(
                    name=finger,
                    mode=FingerState.MODE_FORCE if command.in_contact and setpoint > 0 else FingerState.MODE_POSITION,
                    force_setpoint=setpoint,
                    force_measured=command.force_measured,
                    joint_torque=[float(x) for x in command.torque],
                )
            )
            tip = fk.fingertip_position(angles_k, self.robot.fingers)
            fingers[-1].tip_reference.x, fingers[-1].tip_reference.y = float(target[0]), float(target[1])
            fingers[-1].tip_position.x, fingers[-1].tip_position.y = float(tip[0]), float(tip[1])
        message = JointState(name=list(FINGER_JOINTS), effort=efforts)
        message.header.stamp = to_stamp(tick)
        self.command_pub.publish(message)
        state = GripperState(fingers=fingers, force_limit=self.gains.force_limit)
        state.header.stamp, state.header.frame_id = to_stamp(tick), "palm"
        self.state_pub.publish(state)


def main(args: list[str] | None = None) -> None:
    run_node(GripperControllerNode, args)
