"""A mission bag as numpy time series: what the metrics and the figures are computed from.

Every series is keyed by header stamp (sim time, seconds from the first ground-truth sample). Ground
truth gives the vehicle and the object (and the contacts, when the simulator publishes them; the
fingertip force sensors otherwise); the controllers' state topics give references and errors; the
robot description and joint_states give the gripper and the fingertips in world (forward kinematics of
the true vehicle pose). When the simulator restarted during the recording, the series are those of the
last run. Images are not read.

A mission's bag holds some 13 messages a tick of what the series are built from (45 thousand in a
35-s mission), each deserialized into objects that stay alive until the arrays are built. Python's
cyclic garbage collector, triggered by the count of objects allocated, went over the growing heap
again and again: three quarters of the time spent deserializing (1.7 s against 0.43 s with it paused,
a 35-s mission's bag on a slow 2-core host). The messages hold no reference cycles, so they are
freed by reference counting alike; `load_series` pauses the collector (`collector_paused`).
"""

from __future__ import annotations

import gc
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from iauv_common.contract import FINGERS, OBJECT, wrench_topic
from iauv_common.message_definitions import stack_typestore
from iauv_common.robot_model import RobotModel
from numpy.typing import NDArray
from rosbags.highlevel import AnyReader

Array = NDArray[np.float64]
NAMESPACE = "/iauv/"
RESTART_NS = 500_000_000  # the recorder's sim clock going back this much is a restarted simulator
TOPICS = [
    "gripper/finger_1/wrench",
    "gripper/finger_2/wrench",
    "gripper/finger_3/wrench",
    "ground_truth/odom",
    "ground_truth/object",
    "ground_truth/contacts",
    "navigation/odom",
    "control/vehicle_reference",
    "control/arm_state",
    "control/gripper_state",
    "mission/phase",
    "perception/status",
    "perception/object_pose",
    "joint_states",
    "robot_description",
    "thrusters/command",
    "thrusters/command_stamped",
]


def stamp_of(message: Any) -> int:
    return int(message.header.stamp.sec) * 1_000_000_000 + int(message.header.stamp.nanosec)


def vector(v: Any) -> list[float]:
    return [float(v.x), float(v.y), float(v.z)]


def quaternion(q: Any) -> list[float]:
    return [float(q.x), float(q.y), float(q.z), float(q.w)]


def rotation_matrix(q: Array) -> Array:
    return pin.Quaternion(float(q[3]), float(q[0]), float(q[1]), float(q[2])).normalized().toRotationMatrix()


def roll_pitch_yaw(q: Array) -> Array:
    """ZYX Euler angles [rad] of a quaternion (x, y, z, w)."""
    return pin.rpy.matrixToRpy(rotation_matrix(q))


@dataclass
class Trajectory:
    """Poses and twists of one body (Odometry: pose in world, twist in the child frame)."""

    time: Array  # [s]
    position: Array  # N x 3 [m]
    orientation: Array  # N x 4 quaternion (x, y, z, w)
    linear: Array  # N x 3 [m/s]
    angular: Array  # N x 3 [rad/s]

    def euler(self) -> Array:
        return np.array([roll_pitch_yaw(q) for q in self.orientation]) if len(self.time) else np.zeros((0, 3))

    def select(self, mask: Array) -> Trajectory:
        """The samples where `mask` (bool, one per sample) is true."""
        return Trajectory(
            self.time[mask], self.position[mask], self.orientation[mask], self.linear[mask], self.angular[mask]
        )

    def at(self, times: Array) -> Trajectory:
        """Samples at the given times (nearest earlier sample)."""
        index = np.clip(np.searchsorted(self.time, times + 1e-9, side="right") - 1, 0, len(self.time) - 1)
        return Trajectory(
            self.time[index], self.position[index], self.orientation[index], self.linear[index], self.angular[index]
        )


@dataclass
class MissionSeries:
    start_ns: int
    vehicle: Trajectory
    navigation: Trajectory
    reference: Trajectory
    object: Trajectory
    finger_force: Array  # N x 3, normal force of each fingertip on the object [N] (ground truth, or sensed)
    finger_force_time: Array
    arm_time: Array
    flange_reference: Array  # N x 3 in arm_base [m]
    flange_measured: Array
    gripper_time: Array
    tip_reference: Array  # N x 3 fingers x 3 (finger frame 7) [m]
    tip_position: Array
    force_measured: Array  # N x 3 [N] (the fingertip sensors, as the gripper controller saw them)
    force_limit: float
    force_setpoint: float
    phases: list[tuple[float, str, str]]  # (time, phase name, reason), each transition
    pose_time: Array  # time of each image's status
    pose_valid: Array
    estimate_time: Array
    estimate_camera_position: Array  # N x 3: object in camera_optical [m] (perception/object_pose)
    estimate_camera_orientation: Array  # N x 4
    joint_time: Array
    joint_names: list[str]
    joint_positions: Array  # N x 13
    robot_description: str
    thrust_time: Array
    thrust: Array
    first_tick_ns: int = 0  # the first joint_states of the run
    restarts: int = 0  # simulator restarts seen in the bag (the series are of the last run)
    counts: dict[str, int] = field(default_factory=dict)

    def seconds(self, stamps: list[int]) -> Array:
        return (np.asarray(stamps, dtype=np.int64) - self.start_ns) * 1e-9


def trajectory(rows: list[tuple[int, Any]], start: int) -> Trajectory:
    if not rows:
        empty = np.zeros((0, 3))
        return Trajectory(np.zeros(0), empty, np.zeros((0, 4)), empty, empty)
    rows = sorted(rows, key=lambda r: r[0])
    return Trajectory(
        (np.array([r[0] for r in rows], dtype=np.int64) - start) * 1e-9,
        np.array([vector(m.pose.pose.position) for _, m in rows]),
        np.array([quaternion(m.pose.pose.orientation) for _, m in rows]),
        np.array([vector(m.twist.twist.linear) for _, m in rows]),
        np.array([vector(m.twist.twist.angular) for _, m in rows]),
    )


def read_messages(bag: Path, until_ns: int | None = None) -> tuple[dict[str, list[tuple[int, Any]]], int]:
    """Deserialized messages of TOPICS of the last run by topic (without the namespace), with their
    header stamps (log times for messages without a header), and the number of restarts before it;
    with `until_ns`, only those stamped at or before it (sim time [ns])."""
    messages: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    latched: dict[str, list[tuple[int, Any]]] = {}
    restarts, last_log = 0, None
    with AnyReader([bag], default_typestore=stack_typestore()) as reader:
        wanted = {NAMESPACE + t for t in TOPICS}
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, log_time, raw in reader.messages(connections=connections):
            if last_log is not None and log_time < last_log - RESTART_NS:
                restarts += 1
                latched = {k: v for k, v in messages.items() if k == "robot_description"}
                messages = defaultdict(list, latched)
            last_log = log_time
            message = reader.deserialize(raw, connection.msgtype)
            name = connection.topic.removeprefix(NAMESPACE)
            stamp = stamp_of(message) if hasattr(message, "header") else log_time  # log time: the recorder's sim clock
            if until_ns is not None and stamp > until_ns and name != "robot_description":
                continue
            messages[name].append((stamp, message))
    return messages, restarts


@contextmanager
def collector_paused() -> Iterator[None]:
    """Python's cyclic garbage collector off for the block (module docstring), and on again after it
    if it was on before, also when the block raises."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


@collector_paused()
def load_series(bag: Path, until_ns: int | None = None) -> MissionSeries:
    """The series of a mission bag (module docstring), with the cyclic garbage collector paused."""
    m, restarts = read_messages(bag, until_ns)
    if not m.get("ground_truth/odom"):
        raise ValueError(f"{bag} has no /iauv/ground_truth/odom: not a mission bag of our simulator")
    if not m.get("robot_description"):
        raise ValueError(f"{bag} has no /iauv/robot_description")
    start = min(s for s, _ in m["ground_truth/odom"])

    def seconds(rows: list[tuple[int, Any]]) -> Array:
        return (np.array([r[0] for r in rows], dtype=np.int64) - start) * 1e-9 if rows else np.zeros(0)

    contacts = sorted(m.get("ground_truth/contacts", []), key=lambda r: r[0])
    if contacts:
        finger_force = np.zeros((len(contacts), 3))
        for i, (_, message) in enumerate(contacts):
            for contact in message.contacts:
                if contact.body_b == OBJECT and contact.body_a.endswith("_tip"):
                    finger_force[i, FINGERS.index(contact.body_a.removesuffix("_tip"))] += contact.normal_force
        finger_force_time = seconds(contacts)
    else:  # no ground-truth contacts: the fingertip force sensors
        sensed = [sorted(m.get(wrench_topic(f), []), key=lambda r: r[0]) for f in FINGERS]
        count = min(len(rows) for rows in sensed)
        finger_force = np.array(
            [[float(np.linalg.norm(vector(rows[i][1].wrench.force))) for rows in sensed] for i in range(count)]
        ).reshape(count, 3)
        finger_force_time = seconds(sensed[0][:count])
    arm = sorted(m.get("control/arm_state", []), key=lambda r: r[0])
    gripper = sorted(m.get("control/gripper_state", []), key=lambda r: r[0])

    def finger_points(attribute: str) -> Array:
        return np.array([[vector(getattr(f, attribute)) for f in message.fingers] for _, message in gripper]).reshape(
            -1, 3, 3
        )

    phases: list[tuple[float, str, str]] = []
    for stamp, message in sorted(m.get("mission/phase", []), key=lambda r: r[0]):
        if not phases or phases[-1][1] != message.name:
            phases.append(((stamp - start) * 1e-9, message.name, message.reason))
    status = sorted(m.get("perception/status", []), key=lambda r: r[0])
    estimates = sorted(m.get("perception/object_pose", []), key=lambda r: r[0])
    joints = sorted(m.get("joint_states", []), key=lambda r: r[0])
    stamped = sorted(m.get("thrusters/command_stamped", []), key=lambda r: r[0])
    thrust = [(s, list(t.thrust)) for s, t in stamped] or [
        (s, list(t.data)) for s, t in sorted(m.get("thrusters/command", []), key=lambda r: r[0])
    ]
    limit = float(gripper[-1][1].force_limit) if gripper else float("nan")
    setpoint = max((float(f.force_setpoint) for _, g in gripper for f in g.fingers), default=float("nan"))
    return MissionSeries(
        start_ns=start,
        vehicle=trajectory(m["ground_truth/odom"], start),
        navigation=trajectory(m.get("navigation/odom", []), start),
        reference=trajectory(m.get("control/vehicle_reference", []), start),
        object=trajectory(m.get("ground_truth/object", []), start),
        finger_force=finger_force,
        finger_force_time=finger_force_time,
        arm_time=seconds(arm),
        flange_reference=np.array([vector(s.flange_reference.position) for _, s in arm]).reshape(-1, 3),
        flange_measured=np.array([vector(s.flange_measured.position) for _, s in arm]).reshape(-1, 3),
        gripper_time=seconds(gripper),
        tip_reference=finger_points("tip_reference"),
        tip_position=finger_points("tip_position"),
        force_measured=np.array([[f.force_measured for f in g.fingers] for _, g in gripper]).reshape(-1, 3),
        force_limit=limit,
        force_setpoint=setpoint,
        phases=phases,
        pose_time=seconds(status),
        pose_valid=np.array([bool(s.valid) for _, s in status], dtype=bool),
        estimate_time=seconds(estimates),
        estimate_camera_position=np.array([vector(e.pose.pose.position) for _, e in estimates]).reshape(-1, 3),
        estimate_camera_orientation=np.array([quaternion(e.pose.pose.orientation) for _, e in estimates]).reshape(
            -1, 4
        ),
        joint_time=seconds(joints),
        joint_names=list(joints[0][1].name) if joints else [],
        joint_positions=np.array([list(j.position) for _, j in joints]).reshape(len(joints), -1),
        robot_description=str(m["robot_description"][-1][1].data),
        thrust_time=seconds(thrust),
        thrust=np.array([values for _, values in thrust]) if thrust else np.zeros((0, 0)),
        first_tick_ns=joints[0][0] if joints else start,
        restarts=restarts,
        counts={topic: len(rows) for topic, rows in m.items()},
    )


def world_frames(series: MissionSeries, frames: list[str], times: Array | None = None) -> dict[str, list[pin.SE3]]:
    """World placements of robot frames (true vehicle pose and encoder joint positions) at `times`
    (default: every joint_states stamp)."""
    times = series.joint_time if times is None else times
    robot = RobotModel(series.robot_description)
    vehicle = series.vehicle.at(times)
    index = np.clip(np.searchsorted(series.joint_time, times + 1e-9, side="right") - 1, 0, len(series.joint_time) - 1)
    out: dict[str, list[pin.SE3]] = {f: [] for f in frames}
    for i, k in enumerate(index):
        q = robot.configuration(dict(zip(series.joint_names, series.joint_positions[k], strict=True)))
        world_from_base = pin.SE3(rotation_matrix(vehicle.orientation[i]), vehicle.position[i])
        for frame in frames:
            out[frame].append(world_from_base * robot.placement_in_base(q, frame))
    return out
