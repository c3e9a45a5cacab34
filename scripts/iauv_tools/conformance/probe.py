"""The conformance probe: the smallest contract v2 stack. It records every sensor message the simulator
publishes (stamp and frame), declares the stack ready on `stack/ready` once it is matched to every
topic the simulator lists, answers each tick with stamped commands that hold the vehicle and the joints
(zero thrust, a PD on the joints), and sends one non-finite thrust command at a tick, before that
tick's valid one, to see it rejected (iauv_tools.conformance.checks judges it all). Its command
publishers offer no liveliness lease, as a minimal third-party stack's do: a simulator then awaits a
tick's answer only its lockstep_timeout, and a broken simulator that loses a tick cannot hold the kit.
"""

from __future__ import annotations

import math
import time
import xml.etree.ElementTree as ElementTree

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from iauv_common import contract
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import stamp_of
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import LATCHED, RELIABLE, SENSOR
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from iauv_msgs.msg import Readiness, SimulatorInfo, ThrusterCommand
from iauv_tools.conformance.checks import Observations

TYPES = {
    contract.GPS: NavSatFix,
    contract.PRESSURE: FluidPressure,
    contract.IMU: Imu,
    contract.DVL: TwistWithCovarianceStamped,
    contract.IMAGE: Image,
    contract.CAMERA_INFO: CameraInfo,
    **{contract.wrench_topic(f): WrenchStamped for f in contract.FINGERS},
}
DEEP = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
BAD_COMMAND_TICK = 50  # the tick whose thrust first comes non-finite
DELAYED_TICK = 30  # lockstep: the probe answers this tick DELAY late; the next tick must wait for it
DELAY = 0.3  # [s, wall]
HOLD_GAIN = 20.0  # [N m/rad] of the probe's joint PD


class Probe(LeanNode):
    def __init__(self, namespace: str) -> None:
        super().__init__("conformance_probe", namespace=namespace)
        self.observed = Observations()
        self.hold: dict[str, float] | None = None
        self.thrusters: int | None = None
        self.declared = False
        for topic, kind in TYPES.items():
            self.observed.samples[topic] = []
            self.create_subscription(kind, topic, lambda m, t=topic: self.on_sensor(t, m), SENSOR)
        # reliable and deep: on a loaded machine a slow reader must not lose ticks the simulator did publish
        self.create_subscription(JointState, contract.JOINT_STATES, self.on_tick, DEEP)
        self.create_subscription(Clock, contract.CLOCK, self.on_clock, DEEP)
        self.create_subscription(SimulatorInfo, contract.SIMULATOR_INFO, self.on_info, LATCHED)
        self.create_subscription(String, contract.ROBOT_DESCRIPTION, self.on_description, LATCHED)
        self.create_subscription(DiagnosticArray, contract.DIAGNOSTICS, self.on_diagnostics, RELIABLE)
        self.create_subscription(TFMessage, contract.TF, self.on_tf, RELIABLE)
        self.thrust_pub = self.create_publisher(ThrusterCommand, contract.THRUST_COMMAND_STAMPED, RELIABLE)
        self.arm_pub = self.create_publisher(JointState, contract.ARM_COMMAND, RELIABLE)
        self.gripper_pub = self.create_publisher(JointState, contract.GRIPPER_COMMAND, RELIABLE)
        self.ready_pub = self.create_publisher(Readiness, contract.STACK_READY, LATCHED)
        self.rejected_now = 0
        self.started = time.monotonic()

    # -- the handshake -------------------------------------------------------------------------------
    def poll(self) -> None:
        """Declare the stack ready once matched to every topic of the simulator; note the graph's QoS."""
        if self.declared or self.observed.info is None or self.thrusters is None:
            return
        offered = set(self.observed.info["published_topics"])
        if any(s.topic_name in offered and not s.get_publisher_count() for s in self.subscriptions):
            return
        for topic in (*TYPES, contract.JOINT_STATES, contract.ROBOT_DESCRIPTION, contract.SIMULATOR_INFO):
            name = self.resolve_topic_name(topic)
            publishers = self.get_publishers_info_by_topic(name)
            self.observed.types[topic] = publishers[0].topic_type if publishers else ""
            self.observed.reliable[topic] = bool(publishers) and all(
                p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers
            )
            self.observed.latched[topic] = any(
                p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers
            )
        self.ready_pub.publish(Readiness(node=self.get_fully_qualified_name(), ready=True, detail="conformance probe"))
        self.declared = True
        self.started = time.monotonic()

    def on_info(self, message: SimulatorInfo) -> None:
        self.observed.sessions.append(message.session)
        self.observed.info = {
            "contract_version": message.contract_version,
            "name": message.name,
            "stepping": message.stepping,
            "control_period_ns": message.control_period_ns,
            "realtime_factor": message.realtime_factor,
            "published_topics": list(message.published_topics),
        }

    def on_description(self, message: String) -> None:
        try:
            RobotModel(message.data)
        except Exception as error:  # any failure to read it is the finding
            self.observed.description_ok = f"not usable: {error}"
            return
        self.observed.description_ok = None
        links = {link.get("name") for link in ElementTree.fromstring(message.data).findall("link")}
        self.thrusters = 0
        while contract.thruster_frame(self.thrusters) in links:
            self.thrusters += 1

    # -- observations --------------------------------------------------------------------------------
    def on_sensor(self, topic: str, message: object) -> None:
        if self.observed.restart_index is None:  # rates and frames are judged before a restart
            self.observed.samples[topic].append((stamp_of(message), message.header.frame_id))

    def on_clock(self, message: Clock) -> None:
        self.observed.clock.append(message.clock.sec * 1_000_000_000 + message.clock.nanosec)

    def on_tf(self, message: TFMessage) -> None:
        self.observed.tf_children |= {t.child_frame_id for t in message.transforms}

    def on_diagnostics(self, message: DiagnosticArray) -> None:
        total = 0
        for status in message.status:
            total += sum(int(v.value) for v in status.values if v.key.startswith("rejected "))
        self.rejected_now = total
        if self.observed.bad_command_sent and self.observed.restart_index is None:  # a new world counts anew
            self.observed.rejected_after = total

    # -- answering -----------------------------------------------------------------------------------
    def on_tick(self, state: JointState) -> None:
        stamp = stamp_of(state)
        o = self.observed
        if o.ticks and stamp < o.ticks[-1] and o.restart_index is None:
            o.restart_index = len(o.ticks)
        elif o.restart_index is None:
            o.wall_before_restart = time.monotonic() - self.started
        o.ticks.append(stamp)
        o.state_finite &= all(math.isfinite(v) for v in (*state.position, *state.velocity))
        if not self.declared or self.thrusters is None:
            return
        position = dict(zip(state.name, state.position, strict=True))
        velocity = dict(zip(state.name, state.velocity, strict=True))
        if self.hold is None:
            self.hold = dict(position)
        if len(o.ticks) == BAD_COMMAND_TICK and not o.bad_command_sent:
            o.rejected_before = self.rejected_now
            self.thrust_pub.publish(ThrusterCommand(header=state.header, thrust=[math.nan] * self.thrusters))
            o.bad_command_sent = True
        if len(o.ticks) == DELAYED_TICK and o.info["stepping"] == "lockstep":
            time.sleep(DELAY)  # a slow stack: a lockstep simulator waits, a free-running one goes on
            o.delayed_tick = stamp
        self.thrust_pub.publish(ThrusterCommand(header=state.header, thrust=[0.0] * self.thrusters))
        for publisher, joints in ((self.arm_pub, contract.ARM_JOINTS), (self.gripper_pub, contract.FINGER_JOINTS)):
            effort = [-HOLD_GAIN * (position[j] - self.hold[j]) - 0.2 * HOLD_GAIN * velocity[j] for j in joints]
            publisher.publish(JointState(header=state.header, name=list(joints), effort=effort))
        o.answered += 1
        if o.restart_index is not None:
            o.answered_after_restart += 1

    def finish(self) -> Observations:
        """What was observed; each sensor's lead over the sim time the run reached (a loaded machine may
        deliver /clock late, so the lead is judged against the end, not at each arrival)."""
        o = self.observed
        end = max(o.clock) if o.clock else 0
        o.ahead = {topic: max(s for s, _ in samples) - end for topic, samples in o.samples.items() if samples}
        self.observed.wall_seconds = time.monotonic() - self.started
        return self.observed
