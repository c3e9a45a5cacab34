"""Vehicle controller node: six SISO PIDs and the thruster allocation (iauv_control.vehicle_control) on
the navigation's estimate (odometry_topic), following the reference it publishes on
control/vehicle_reference: a straight path at constant depth with the paper's speed profile (5 s of
trapezoidal acceleration, then cruise, never stopping), started by the mission's navigation phase; a
safe abort ramps the speed down and holds.
"""

from __future__ import annotations

import math

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from iauv_control.pid import PidGains
from iauv_control.ros_support import (
    RELIABLE,
    SENSOR,
    declare_defaults,
    load_defaults,
    quaternion_of,
    run_node,
    stamp_ns,
    to_stamp,
    vector_of,
)
from iauv_control.thruster_allocation import ThrusterAllocation
from iauv_control.tick_sync import TickSynchronizer
from iauv_control.trajectory import SpeedProfile
from iauv_control.vehicle_control import FLIP, RestoringForces, VehicleController, VehicleState
from iauv_msgs.msg import MissionPhase


def state_of(message: Odometry) -> VehicleState:
    pose, twist = message.pose.pose, message.twist.twist
    return VehicleState(
        vector_of(pose.position), quaternion_of(pose.orientation), vector_of(twist.linear), vector_of(twist.angular)
    )


class VehicleControllerNode(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("vehicle_controller", namespace="iauv", **node_options)
        p = declare_defaults(
            self,
            {
                k: v
                for k, v in load_defaults("iauv_control", "control").items()
                if k in ("control_period", "wait_for_phase", "odometry_topic", "vehicle", "reference")
            },
        )
        v, r = p["vehicle"], p["reference"]
        self.period = float(p["control_period"])
        if not self.period > 0.0:
            raise ValueError("control_period must be positive")
        vectors = {k: np.asarray(v[k], dtype=float) for k in ("kp", "ki", "kd", "output_limit", "integral_limit")}
        if any(vec.shape != (6,) or np.any(vec < 0.0) for vec in vectors.values()):
            raise ValueError("vehicle gains and limits need 6 values >= 0")
        gains = PidGains(
            vectors["kp"], vectors["ki"], vectors["kd"], vectors["output_limit"], vectors["integral_limit"]
        )
        weight = float(v["mass"]) * float(v["gravity"])
        restoring = RestoringForces(
            weight,
            float(v["buoyancy_ratio"]) * weight,
            np.zeros(3),
            FLIP @ np.asarray(v["centre_of_buoyancy"], dtype=float),
        )
        t = v["thrusters"]
        allocation = ThrusterAllocation(
            np.asarray(t["positions"], float).reshape(-1, 3),
            np.asarray(t["directions"], float).reshape(-1, 3),
            float(t["max_thrust"]),
        )
        self.controller = VehicleController(gains, restoring, allocation)
        self.profile = SpeedProfile(float(r["cruise_speed"]), float(r["acceleration_time"]), float(r["jerk_fraction"]))
        self.heading = float(r["heading"])
        self.depth = float(r["depth"])
        self.sync = TickSynchronizer(["navigation"] + (["phase"] if bool(p["wait_for_phase"]) else []))
        self.odometry: dict[int, Odometry] = {}
        self.phase = MissionPhase.IDLE
        self.start: np.ndarray | None = None
        self.thrust_pub = self.create_publisher(Float64MultiArray, "thrusters/command", RELIABLE)
        self.reference_pub = self.create_publisher(Odometry, "control/vehicle_reference", RELIABLE)
        self.create_subscription(Odometry, str(p["odometry_topic"]), self.on_odometry, RELIABLE)
        self.create_subscription(MissionPhase, "mission/phase", self.on_phase, RELIABLE)
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    def on_odometry(self, message: Odometry) -> None:
        stamp = stamp_ns(message.header.stamp)
        self.odometry[stamp] = message
        if self.start is None:
            self.start = vector_of(message.pose.pose.position)
        self.sync.note("navigation", stamp)
        self.answer()

    def on_phase(self, message: MissionPhase) -> None:
        now = stamp_ns(message.header.stamp)
        if message.phase in (
            MissionPhase.NAVIGATION,
            MissionPhase.TRACKING,
            MissionPhase.POSITIONING,
            MissionPhase.GRASPING,
            MissionPhase.LIFTING,
            MissionPhase.COMPLETED,
        ):
            self.profile.start(now * 1e-9)
        elif message.phase == MissionPhase.ABORTED:
            self.profile.stop(now * 1e-9)
        self.phase = message.phase
        self.sync.note("phase", now)
        self.answer()

    def on_tick(self, message: JointState) -> None:
        self.sync.start_tick(stamp_ns(message.header.stamp))
        self.answer()

    def reference(self, now: float) -> VehicleState:
        distance, speed, _ = self.profile.sample(now)
        start = self.start if self.start is not None else np.zeros(3)
        direction = np.array([math.cos(self.heading), math.sin(self.heading), 0.0])
        position = np.array([start[0], start[1], self.depth]) + distance * direction
        half = 0.5 * self.heading
        return VehicleState(
            position, np.array([0.0, 0.0, math.sin(half), math.cos(half)]), np.array([speed, 0.0, 0.0]), np.zeros(3)
        )

    def answer(self) -> None:
        tick = self.sync.ready()
        if tick is None:
            return
        self.sync.answer(tick)
        odometry = self.odometry.get(tick)
        self.odometry = {s: m for s, m in self.odometry.items() if s >= tick}
        if odometry is None:
            return
        reference = self.reference(tick * 1e-9)
        thrust, _ = self.controller.update(state_of(odometry), reference, self.period)
        self.thrust_pub.publish(Float64MultiArray(data=[float(x) for x in thrust]))
        message = Odometry()
        message.header.stamp, message.header.frame_id, message.child_frame_id = to_stamp(tick), "world", "base_link"
        pose = message.pose.pose
        pose.position.x, pose.position.y, pose.position.z = (float(x) for x in reference.position)
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (
            float(x) for x in reference.orientation
        )
        message.twist.twist.linear.x = float(reference.linear_velocity[0])
        self.reference_pub.publish(message)


def main(args: list[str] | None = None) -> None:
    run_node(VehicleControllerNode, args)
