"""The base of the nodes that answer the simulator's ticks: the tick plumbing written once.

It owns the tick (joint_states) and the synchroniser that decides when to answer it
(iauv_common.tick_sync), the stamped buffers of the node's inputs with one pruning horizon, the
latches of robot_description (-> RobotModel) and grasp/plan_object, the mission phase, the
join of a camera frame's perception status and pose, and the fingertip force sensors. A subclass
says which of them it uses, and implements answer(tick).

In lockstep a tick is answered once every required input is in; only a sensor sample lost on its way
(sensor data is best effort) is given up on, `sensor_patience` after the tick's joint_states, and the
perception of a camera frame whose image was lost on its way to the pose estimator, `frame_patience`
after it. In
realtime (docs/interfaces.md, "Stepping") a tick whose inputs are not all in `answer_deadline` after
its joint_states is answered then, with the newest inputs at or before it (`Tick.complete` is False): a
controller of a free-running simulator answers the newest state with what it has. Sensor inputs are
always the newest at or before the tick, so their stamps need not equal the tick's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import PoseWithCovarianceStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import CameraInfo, JointState
from std_msgs.msg import String

from iauv_common import contract
from iauv_common.contract import Phase
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import plan_contacts, se3_of, stamp_of, vector_of
from iauv_common.ros.qos import LATCHED, RELIABLE, SENSOR
from iauv_common.ros.stack_node import StackNode
from iauv_common.tick_sync import StampedBuffer, TickSynchronizer
from iauv_msgs.msg import GraspPlan, MissionPhase, PoseEstimateStatus

HORIZON_NS = 2_000_000_000  # inputs older than this behind the newest tick are forgotten
SENSOR_NOTES = 8  # sensor stamps kept per sensor for a restart
PLACEMENT_WITHIN_NS = 20_000_000  # a camera frame is placed at a tick at most this far from its stamp


@dataclass(frozen=True)
class PhaseState:
    phase: Phase
    start: float  # [s] sim time at which it began
    reason: str


IDLE = PhaseState(Phase.IDLE, 0.0, "")


@dataclass(frozen=True)
class Tick:
    """What a node answers: the tick and its inputs."""

    stamp: int  # [ns]
    joints: JointState
    odometry: Odometry | None  # the navigation estimate of the tick (the newest one if not complete)
    phase: PhaseState  # as the sequencer published it for the previous tick
    complete: bool  # every required input of the tick was in (always so in lockstep)

    @property
    def time(self) -> float:
        return self.stamp * 1e-9


@dataclass(frozen=True)
class Perception:
    """One camera frame's perception: its status and, when valid, its pose (camera_optical)."""

    stamp: int
    status: PoseEstimateStatus
    pose: PoseWithCovarianceStamped | None


class TickedNode(StackNode):
    def __init__(
        self,
        name: str,
        *,
        robot: bool = False,
        plan: bool = False,
        wrenches: bool = False,
        perception: bool = False,
        **node_options: object,
    ) -> None:
        """Args: whether the node needs the robot's description, the grasp plan, the fingertip force
        sensors, and the perception of every camera frame before a tick. The subclass then creates its
        own sensor subscriptions and calls start_ticking()."""
        super().__init__(name, **node_options)
        self.needs_robot, self.needs_plan, self.perception, self.wrenches = robot, plan, perception, wrenches
        self.wait_for_phase = False
        self.sync = TickSynchronizer()
        self.robot: RobotModel | None = None
        self.plan: tuple[np.ndarray, np.ndarray] | None = None
        self.joints: StampedBuffer[JointState] = StampedBuffer()
        self.odometry: StampedBuffer[Odometry] = StampedBuffer()
        self.phases: StampedBuffer[PhaseState] = StampedBuffer()
        self.forces: dict[str, StampedBuffer[np.ndarray]] = {f: StampedBuffer() for f in contract.FINGERS}
        self._statuses: dict[int, PoseEstimateStatus] = {}
        self._poses: dict[int, PoseWithCovarianceStamped] = {}
        self._perceived: dict[int, Perception] = {}  # complete, not yet handed to on_perception
        self.answered_ticks = 0
        self.late_answers = 0  # realtime: answered at the deadline with older inputs
        self.sensor_gaps = 0  # lockstep: answered without a sensor sample that never came (sensor_patience)
        self.frame_gaps = 0  # lockstep: announced frames whose perception never came (frame_patience)
        self.skipped_ticks = 0  # a newer tick came before this one could be answered
        self._sensor_notes: dict[str, list[int]] = {}  # the latest stamps of each sensor (a restart keeps some)
        # The executor handles the messages of one wait in the order of the subscriptions: latched data
        # and the simulator's sensors first, then the tick, then what the stack computes from the tick,
        # so that a tick's sensors are always in before the tick is answered.
        if robot:
            self.create_subscription(String, contract.ROBOT_DESCRIPTION, self._on_description, LATCHED)
        if plan:
            self.create_subscription(GraspPlan, contract.GRASP_PLAN_OBJECT, self._on_plan, LATCHED)
        if wrenches:
            for finger in contract.FINGERS:
                self.create_subscription(
                    WrenchStamped, contract.wrench_topic(finger), lambda m, f=finger: self._on_wrench(f, m), SENSOR
                )
        if perception:
            self.create_subscription(CameraInfo, contract.CAMERA_INFO, self._on_camera, SENSOR)
        self._deadline = self.create_timer(
            self.stack_config.answer_deadline, self._on_deadline, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self._deadline.cancel()
        self._patience = self.create_timer(
            self.stack_config.sensor_patience, self._on_patience, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self._patience.cancel()
        self._frame_patience = self.create_timer(
            self.stack_config.frame_patience, self._on_frame_patience, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self._frame_patience.cancel()

    def start_ticking(
        self,
        odometry_topic: str | None = None,
        phase: bool = False,
        wait_for_phase: bool = False,
        sensors: tuple[str, ...] = (),
    ) -> None:
        """Subscribe to the tick and to the stack's inputs of each tick: the navigation estimate on
        `odometry_topic` (waited for at the tick's own stamp), the mission phase (waited for at the
        previous tick's stamp when `wait_for_phase`), the perception of the camera frames, and one
        sample within the tick's period of each of `sensors` (note_sensor; with the fingertip forces
        when the node has them), unless wait_for_sensors is off."""
        self.wait_for_phase = phase and wait_for_phase
        if self.stack_config.wait_for_sensors:
            sensors = (*sensors, *(f"wrench {f}" for f in contract.FINGERS if self.wrenches))
        else:
            sensors = ()
        self.sync = TickSynchronizer(
            same_tick=["navigation"] if odometry_topic else [],
            previous_tick=["phase"] if self.wait_for_phase else [],
            frames=self.perception,
            tick_period=sensors,
        )
        self.create_subscription(JointState, contract.JOINT_STATES, self._on_tick, SENSOR)
        if self.perception:
            self.create_subscription(PoseEstimateStatus, contract.PERCEPTION_STATUS, self._on_status, RELIABLE)
            self.create_subscription(PoseWithCovarianceStamped, contract.OBJECT_POSE, self._on_pose, RELIABLE)
        if odometry_topic:
            self.create_subscription(Odometry, odometry_topic, self._on_odometry, RELIABLE)
        if phase:
            self.create_subscription(MissionPhase, contract.MISSION_PHASE, self._on_phase, RELIABLE)
        self.update_readiness()

    # -- what a subclass implements ------------------------------------------------------------------
    def answer(self, tick: Tick) -> None:
        """Compute and publish the node's output for `tick` (called once per answered tick)."""
        raise NotImplementedError

    def on_robot(self, robot: RobotModel) -> None:
        """A (new) robot description arrived."""

    def on_plan(self, contacts: tuple[np.ndarray, np.ndarray]) -> None:
        """A (new) grasp plan arrived: contact points and normals in the object frame."""

    def on_perception(self, perception: Perception, phase: PhaseState) -> None:
        """A camera frame's perception, handed over just before the first tick after the frame is
        answered, with that tick's phase (so that, in lockstep, a tick's answer never depends on how
        fast perception was)."""

    def on_phase(self, phase: PhaseState, message: MissionPhase) -> None:
        """A phase message arrived (the abort reaches the node at once, tick or not)."""

    # -- readiness -----------------------------------------------------------------------------------
    def waiting_for(self) -> list[str]:
        missing = super().waiting_for()
        if self.needs_robot and self.robot is None:
            missing.append(contract.ROBOT_DESCRIPTION)
        if self.needs_plan and self.plan is None:
            missing.append(contract.GRASP_PLAN_OBJECT)
        return missing

    def can_answer(self) -> bool:
        return (not self.needs_robot or self.robot is not None) and (not self.needs_plan or self.plan is not None)

    # -- inputs --------------------------------------------------------------------------------------
    def _on_description(self, message: String) -> None:
        self.robot = RobotModel(message.data)
        self.on_robot(self.robot)
        self.update_readiness()
        self._try_answer()

    def _on_plan(self, message: GraspPlan) -> None:
        self.plan = plan_contacts(message)
        self.on_plan(self.plan)
        self.update_readiness()
        self._try_answer()

    def _on_wrench(self, finger: str, message: WrenchStamped) -> None:
        stamp = stamp_of(message)
        self.forces[finger].add(stamp, vector_of(message.wrench.force))
        self.note_sensor(f"wrench {finger}", stamp)

    def note_sensor(self, name: str, stamp: int) -> None:
        """A sample of sensor `name` stamped `stamp` [ns] arrived (start_ticking's `sensors`)."""
        self.sync.note(name, stamp)
        recent = self._sensor_notes.setdefault(name, [])
        recent.append(stamp)
        del recent[:-SENSOR_NOTES]
        self._try_answer()

    def _on_camera(self, message: CameraInfo) -> None:
        self.sync.announce(stamp_of(message))

    def _on_status(self, message: PoseEstimateStatus) -> None:
        stamp = stamp_of(message)
        self._statuses[stamp] = message
        self._join(stamp)

    def _on_pose(self, message: PoseWithCovarianceStamped) -> None:
        stamp = stamp_of(message)
        self._poses[stamp] = message
        self._join(stamp)

    def _join(self, stamp: int) -> None:
        """A valid status comes with a pose, published first but not always handled first: the frame's
        perception is complete once both are in."""
        status = self._statuses.get(stamp)
        if status is None or (status.valid and stamp not in self._poses):
            return
        del self._statuses[stamp]
        self._perceived[stamp] = Perception(stamp, status, self._poses.pop(stamp, None))
        self.sync.frame_done(stamp)
        self._try_answer()

    def _on_odometry(self, message: Odometry) -> None:
        stamp = stamp_of(message)
        self.odometry.add(stamp, message)
        self.sync.note("navigation", stamp)
        self._try_answer()

    def _on_phase(self, message: MissionPhase) -> None:
        stamp = stamp_of(message)
        state = PhaseState(Phase(message.phase), stamp_of_time(message.phase_start), message.reason)
        self.phases.add(stamp, state)
        self.sync.note("phase", stamp)
        self.on_phase(state, message)
        self._try_answer()

    def _on_tick(self, message: JointState) -> None:
        stamp = stamp_of(message)
        if self.sync.tick is None and self.simulator is None and self.restarts == 0:
            self.get_logger().warning(
                f'a tick without {contract.SIMULATOR_INFO}: a contract v1 simulator (docs/interfaces.md, "Versions")'
            )
        if self.sync.tick is not None and stamp < self.sync.tick:
            self.restart(
                f"sim time went back from {self.sync.tick * 1e-9:.3f} s to {stamp * 1e-9:.3f} s", keep_through=stamp
            )
        if self.sync.pending() is not None and stamp > self.sync.tick:
            self.skipped_ticks += 1
        if not self.sync.start_tick(stamp):
            return
        self.joints.add(stamp, message)
        self._prune(stamp - HORIZON_NS)
        if not self._try_answer():
            if self.stepping == "realtime":
                self._deadline.reset()
            else:  # only sensor samples and lost frames are ever given up on in lockstep
                if self.sync.tick_period:
                    self._patience.reset()
                if self.sync.frames:
                    self._frame_patience.reset()

    def _on_deadline(self) -> None:
        self._deadline.cancel()
        tick = self.sync.pending()
        if tick is not None and self.can_answer():
            self.late_answers += 1
            self._answer(tick, complete=False)

    def _on_patience(self) -> None:
        """Lockstep, sensor_patience after a tick's joint_states: if only sensor samples are missing,
        they were lost on their way (nothing else would ever answer the tick): answer without them."""
        tick = self.sync.pending()
        missing = self.sync.missing()
        if tick is None or not self.can_answer() or not missing:
            self._patience.cancel()
            return
        if not set(missing) <= self.sync.tick_period:
            return  # the stack's own inputs are still to come: they always do; keep waiting
        self._patience.cancel()
        self.sensor_gaps += 1
        self.get_logger().warning(
            f"tick at {tick * 1e-9:.2f} s: no sample of {', '.join(missing)} within "
            f"{self.stack_config.sensor_patience} s; answered with the newest before it"
        )
        self._answer(tick, complete=True)

    def _on_frame_patience(self) -> None:
        """Lockstep, frame_patience after a tick's joint_states: the frames announced before it whose
        perception has not come never will (their images were lost on the way to the pose estimator)."""
        self._frame_patience.cancel()
        if self.sync.pending() is None or not self.can_answer():
            return
        lost = self.sync.give_up_frames()
        if lost:
            self.frame_gaps += len(lost)
            self.get_logger().warning(
                f"tick at {self.sync.tick * 1e-9:.2f} s: no perception of the frame at "
                f"{', '.join(f'{s * 1e-9:.2f}' for s in lost)} s within {self.stack_config.frame_patience} s; "
                "its image is taken as lost"
            )
            self._try_answer()

    def _try_answer(self) -> bool:
        tick = self.sync.ready()
        if tick is None or not self.can_answer():
            return False
        self._deadline.cancel()
        self._patience.cancel()
        self._frame_patience.cancel()
        self._answer(tick, complete=True)
        return True

    def _answer(self, stamp: int, complete: bool) -> None:
        self.sync.answer(stamp)
        joints = self.joints.at(stamp)
        if joints is None:
            return
        odometry = self.odometry.at(stamp)
        if odometry is None and not complete:
            newest = self.odometry.latest_at_or_before(stamp)
            odometry = newest[1] if newest else None
        latest = self.sync.previous if self.wait_for_phase else stamp
        newest = self.phases.latest_at_or_before(latest) if latest is not None else None
        phase = newest[1] if newest else IDLE
        for frame in sorted(s for s in self._perceived if s < stamp):
            self.on_perception(self._perceived.pop(frame), phase)
        self.answered_ticks += 1
        self.answer(Tick(stamp, joints, odometry, phase, complete))

    # -- helpers for subclasses ----------------------------------------------------------------------
    def placement_at(self, stamp: int, frame: str) -> pin.SE3 | None:
        """Where a robot frame was in the navigation's frame at `stamp` [ns]: the navigation estimate and
        the robot's forward kinematics of the tick nearest it (a camera frame of a world whose sensors keep
        their own clock is stamped between ticks; docs/interfaces.md, "Ticks and stamps"). None if that
        tick is more than PLACEMENT_WITHIN_NS away, or its estimate no longer, or not yet, there."""
        nearest = self.joints.nearest(stamp, PLACEMENT_WITHIN_NS)
        if nearest is None:
            return None
        joints, odometry = nearest[1], self.odometry.at(nearest[0])
        if joints is None or odometry is None or self.robot is None:
            return None
        q = self.robot.configuration(dict(zip(joints.name, joints.position, strict=True)))
        return se3_of(odometry.pose.pose) * self.robot.placement_in_base(q, frame)

    def force_at(self, finger: str, stamp: int) -> np.ndarray:
        """The newest sensed contact force on a fingertip at or before `stamp` [N] (finger_N_tip)."""
        newest = self.forces[finger].latest_at_or_before(stamp)
        return newest[1] if newest is not None else np.zeros(3)

    def _prune(self, before: int) -> None:
        for buffer in (self.joints, self.odometry, self.phases, *self.forces.values()):
            buffer.prune(before)
        for frames in (self._statuses, self._poses, self._perceived):
            for stamp in [s for s in frames if s < before]:
                del frames[stamp]

    def on_restart(self, keep_through: int | None) -> None:
        self.sync.reset()
        for buffer in (self.joints, self.odometry, self.phases, *self.forces.values()):
            buffer.keep_through(keep_through)
        for frames in (self._statuses, self._poses, self._perceived):
            for stamp in [s for s in frames if keep_through is None or s > keep_through]:
                del frames[stamp]
        for stream, buffer in (("navigation", self.odometry), ("phase", self.phases)):
            for stamp in buffer.stamps():
                self.sync.note(stream, stamp)
        # the new session's sensor samples that came before its first tick
        self._sensor_notes = {
            name: [s for s in stamps if keep_through is not None and s <= keep_through]
            for name, stamps in self._sensor_notes.items()
        }
        for name, stamps in self._sensor_notes.items():
            for stamp in stamps:
                self.sync.note(name, stamp)
        self._deadline.cancel()
        self._patience.cancel()
        self._frame_patience.cancel()


def stamp_of_time(stamp: object) -> float:
    """A builtin_interfaces/Time as seconds."""
    return stamp.sec + stamp.nanosec * 1e-9
