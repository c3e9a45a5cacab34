"""The mission's sequencer node (`scripts/iauv run iauv_mission sequencer`): it measures each tick and
publishes mission/phase (iauv_mission.phases), and it is the stack's side of the start-up handshake.

It answers a tick like a controller (iauv_common.ros.ticked_node): once the tick's navigation estimate
(the controllers' odometry_topic) and the perception of every camera frame before it are in. The
gripper-object distance, the hand's alignment and the carried pose come from the navigation, the
arm's forward kinematics on robot_description and the object track (iauv_control.object_track, the
same as the arm controller's); the grip from the fingertip force sensors. It never reads ground truth.

Handshake (docs/interfaces.md, "Start-up"): it gathers the readiness every participant publishes on
stack/node_ready and publishes stack/ready, ready once every participant and itself are. The mission
starts (NAVIGATION) at the first tick it answers once the stack is ready. An abort on mission/abort
(the orchestrator's, when a process dies) is published at once, without waiting for a tick. When the
simulator restarts, the mission starts over.
"""

from __future__ import annotations

import numpy as np
from iauv_common import contract
from iauv_common.contract import FINGERS, Phase
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.conversions import se3_of, to_stamp
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import LATCHED, LATCHED_PER_PUBLISHER, RELIABLE
from iauv_common.ros.readiness import readers_not_matched
from iauv_common.ros.spinning import run_node
from iauv_common.ros.ticked_node import Perception, PhaseState, Tick, TickedNode
from std_msgs.msg import String

from iauv_control.grasp_targets import GraspGeometry, grasp_geometry
from iauv_control.track_observation import new_track
from iauv_mission.config import SequencerParameters
from iauv_mission.phases import Observation, PhaseMachine, hand_measures
from iauv_msgs.msg import MissionPhase, Readiness


class Sequencer(TickedNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("sequencer", robot=True, plan=True, wrenches=True, perception=True, **node_options)
        defaults = package_defaults("iauv_control", "control") | package_defaults("iauv_mission", "sequencer")
        self.config = c = node_config(self, SequencerParameters, defaults)
        namespace = self.get_namespace().rstrip("/")
        self.participants = {name if name.startswith("/") else f"{namespace}/{name}" for name in c.participants}
        self.readiness: dict[str, Readiness] = {}
        self.stack_is_ready = False
        self.machine = PhaseMachine(c.phases)
        self.track = new_track(self.config.tracking)
        self.grasp: GraspGeometry | None = None
        self.frames_seen: list[bool] = []
        self.sim_time = 0.0
        self.phase_pub = self.create_publisher(MissionPhase, contract.MISSION_PHASE, RELIABLE)
        self.stack_ready_pub = self.create_publisher(Readiness, contract.STACK_READY, LATCHED)
        self.create_subscription(Readiness, contract.NODE_READY, self.on_node_ready, LATCHED_PER_PUBLISHER)
        self.create_subscription(String, contract.MISSION_ABORT, self.on_abort, RELIABLE)
        self.start_ticking(odometry_topic=c.odometry_topic)
        self.publish_stack_readiness()

    # -- the handshake -------------------------------------------------------------------------------
    def on_node_ready(self, message: Readiness) -> None:
        self.readiness[message.node] = message
        self.update_readiness()

    def update_readiness(self) -> None:
        super().update_readiness()
        if hasattr(self, "readiness"):
            self.publish_stack_readiness()

    def waiting_for(self) -> list[str]:
        """Also: the phase publisher matched by every reader the graph shows (the recorder, a mission's
        monitor): the topic is volatile, and a phase sent before the match, NAVIGATION say, would be lost
        to it (iauv_common.ros.readiness.readers_not_matched)."""
        missing = super().waiting_for()
        if readers_not_matched(self, self.phase_pub):
            missing.append(f"{self.phase_pub.topic_name} matched by every reader")
        return missing

    def unrecorded(self) -> list[str]:
        """What a recorder among the participants is not subscribed to yet, of the topics the
        participants and the sequencer publish (so that the bag holds every tick of every one)."""
        published = {p.topic_name for p in self.publishers} - set(contract.ROS_HOUSEKEEPING)
        for name in self.participants:
            if name in self.readiness:
                published |= set(self.readiness[name].published_topics)
        lines = []
        for name in sorted(self.participants):
            message = self.readiness.get(name)
            if message is not None and message.recorded_topics:
                missing = sorted(published - set(message.recorded_topics))
                if missing:
                    lines.append(
                        f"{name}: not yet subscribed to {', '.join(missing[:4])}" + " ..." * (len(missing) > 4)
                    )
        return lines

    def publish_stack_readiness(self) -> None:
        waiting = sorted(n for n in self.participants if not (n in self.readiness and self.readiness[n].ready))
        own = self.waiting_for()
        unrecorded = [] if waiting else self.unrecorded()
        ready = not waiting and not own and not unrecorded
        if ready == self.stack_is_ready and ready:
            return
        detail = "; ".join(
            [f"{self.get_name()}: {', '.join(own)}"] * bool(own)
            + [f"{n}: {self.readiness[n].detail}" if n in self.readiness else f"{n} (not started)" for n in waiting]
            + unrecorded
        )
        message = Readiness(node="stack", ready=ready, detail=detail, contract_version=contract.CONTRACT_VERSION)
        message.header.stamp = self.get_clock().now().to_msg()
        self.stack_ready_pub.publish(message)
        if ready and not self.stack_is_ready:
            self.get_logger().info(f"the stack is ready: {len(self.participants)} participants")
        self.stack_is_ready = ready

    # -- the mission ---------------------------------------------------------------------------------
    def on_abort(self, message: String) -> None:
        self.machine.abort(self.sim_time, message.data)
        self.get_logger().error(f"{self.sim_time:7.2f} s  mission aborted: {message.data}")
        self.publish_phase(round(self.sim_time * 1e9))

    def on_restart(self, keep_through: int | None) -> None:
        super().on_restart(keep_through)
        self.machine = PhaseMachine(self.config.phases)
        self.machine.reason = "the simulator restarted: the mission starts over"
        self.track = new_track(self.config.tracking)
        self.frames_seen = []

    def on_perception(self, perception: Perception, phase: PhaseState) -> None:
        seen = False
        camera = self.placement_at(perception.stamp, contract.CAMERA_OPTICAL)
        if perception.status.valid and perception.pose is not None and camera is not None:
            covariance = np.asarray(perception.pose.pose.covariance, dtype=float).reshape(6, 6)
            self.track.observe(
                perception.stamp * 1e-9, self.machine.phase, camera, se3_of(perception.pose.pose.pose), covariance
            )
            sigma = float(np.sqrt(np.max(np.linalg.eigvalsh(covariance[:3, :3]))))
            seen = sigma <= self.config.phases.seen_sigma
        self.frames_seen.append(seen)

    def observe(self, tick: Tick) -> Observation:
        robot, c = self.robot, self.config
        q = robot.configuration(dict(zip(tick.joints.name, tick.joints.position, strict=True)))
        world_from_base = se3_of(tick.odometry.pose.pose)
        palm_base = robot.placement_in_base(q, contract.PALM)
        palm = world_from_base * palm_base
        measures = None
        if self.track.pose is not None:
            if self.grasp is None:
                self.grasp = grasp_geometry(*self.plan, robot.fingertip_radius, robot.fingers)
            measures = hand_measures(self.track.pose.actInv(palm), self.grasp, c.arm.safety_height)
        frames, self.frames_seen = tuple(self.frames_seen), []
        return Observation(
            time=tick.time,
            frames_seen=frames,
            palm_to_object=measures and measures.distance,
            axis_angle=measures and measures.axis_angle,
            axis_offset=measures and measures.axis_offset,
            height_error=measures and measures.height_error,
            finger_forces=tuple(float(np.linalg.norm(self.force_at(f, tick.stamp))) for f in FINGERS),
            grip_force=c.gripper.force_setpoint,
            palm_to_carry=float(np.linalg.norm(palm_base.translation - np.asarray(c.arm.carry_position))),
            palm_height=float(palm.translation[2]),
            depth_error=float(world_from_base.translation[2] - c.reference.depth),
        )

    def answer(self, tick: Tick) -> None:
        self.sim_time = tick.time
        if tick.odometry is None:
            return
        if self.machine.phase == Phase.IDLE and self.stack_is_ready:
            self.machine.start(tick.time)
            self.get_logger().info(f"{tick.time:7.2f} s  IDLE -> NAVIGATION: {self.machine.reason}")
        previous = self.machine.phase
        phase = self.machine.step(self.observe(tick))
        if phase != previous:
            self.get_logger().info(f"{tick.time:7.2f} s  {previous.name} -> {phase.name}: {self.machine.reason}")
        self.publish_phase(tick.stamp)

    def publish_phase(self, stamp: int) -> None:
        m = self.machine
        message = MissionPhase(phase=int(m.phase), name=m.phase.name, reason=m.reason, transitions=m.transitions)
        message.header.stamp = to_stamp(stamp)
        message.phase_start = to_stamp(round(m.phase_start * 1e9))
        self.phase_pub.publish(message)


def main(args: list[str] | None = None) -> None:
    run_node(Sequencer, args, "sequencer")
