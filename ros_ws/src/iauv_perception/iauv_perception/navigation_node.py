"""Navigation node: navigation/odom from gps/fix, pressure, imu/data and dvl/twist (iauv_perception.
navigation_filter). It publishes once per IMU sample, stamped with it; a measurement is fused with the
next IMU sample after it arrives (at most one IMU period late). A tick without an IMU sample (seen on
joint_states) still gets an estimate, predicted without it, so a dropout never stalls the controllers.

Beside it, navigation/odom_local (frame `odom`, as REP-105's odom frame) is the same filter without the
absolute position fixes (GPS, pressure): IMU and DVL dead reckoning, which drifts by millimetres over a
manipulation but never jumps. The arm uses it: the object's place relative to the vehicle is what the
hand needs, and a GPS correction (sigma 1.2 m) moves the global estimate by centimetres in seconds.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState, NavSatFix, NavSatStatus

from iauv_control.ros_support import RELIABLE, SENSOR, declare_defaults, load_defaults, run_node, stamp_ns, to_stamp
from iauv_control.vehicle_control import quaternion_to_matrix
from iauv_perception.navigation_filter import FilterConfig, NavigationFilter, geodetic_to_local


class Navigation(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("navigation", namespace="iauv", **node_options)
        p = declare_defaults(self, load_defaults("iauv_perception", "navigation"))
        if int(p["reopen_after"]) < 1:
            raise ValueError("reopen_after must be at least 1")
        for name in ("gps_sigma", "depth_sigma", "dvl_sigma", "orientation_sigma", "imu_rate"):
            if not float(p[name]) > 0.0:
                raise ValueError(f"{name} must be positive")
        self.params = p
        config = FilterConfig(
            gravity=float(p["gravity"]),
            accel_noise=float(p["accel_noise"]),
            gyro_noise=float(p["gyro_noise"]),
            accel_bias_walk=float(p["accel_bias_walk"]),
            gyro_bias_walk=float(p["gyro_bias_walk"]),
            imu_rate=float(p["imu_rate"]),
            orientation_sigma=float(p["orientation_sigma"]),
            dvl_sigma=float(p["dvl_sigma"]),
            depth_sigma=float(p["depth_sigma"]),
            gps_sigma=float(p["gps_sigma"]),
            dvl_position=np.asarray(p["dvl_position"], float),
            pressure_position=np.asarray(p["pressure_position"], float),
            gps_position=np.asarray(p["gps_position"], float),
            initial_position_sigma=float(p["initial_position_sigma"]),
            initial_velocity_sigma=float(p["initial_velocity_sigma"]),
            reopen_after=int(p["reopen_after"]),
        )
        self.filter = NavigationFilter(config)
        self.local = NavigationFilter(config)
        self.pending: list[tuple[int, str, object]] = []
        self.initialised = False
        self.published: int | None = None
        self.odom_pub = self.create_publisher(Odometry, "navigation/odom", RELIABLE)
        self.local_pub = self.create_publisher(Odometry, "navigation/odom_local", RELIABLE)
        self.create_subscription(FluidPressure, "pressure", lambda m: self.buffer(m, "pressure"), SENSOR)
        self.create_subscription(TwistWithCovarianceStamped, "dvl/twist", lambda m: self.buffer(m, "dvl"), SENSOR)
        self.create_subscription(NavSatFix, "gps/fix", lambda m: self.buffer(m, "gps"), SENSOR)
        self.create_subscription(Imu, "imu/data", self.on_imu, SENSOR)
        self.create_subscription(JointState, "joint_states", self.on_tick, SENSOR)

    def buffer(self, message: object, kind: str) -> None:
        self.pending.append((stamp_ns(message.header.stamp), kind, message))

    def fuse_pending(self, now: int) -> None:
        """Measurements up to `now`, in stamp order, then pressure, DVL, GPS within a stamp."""
        rank = {"pressure": 0, "dvl": 1, "gps": 2}
        ready = sorted((m for m in self.pending if m[0] <= now), key=lambda m: (m[0], rank[m[1]]))
        self.pending = [m for m in self.pending if m[0] > now]
        p = self.params
        for _, kind, message in ready:
            if kind == "pressure":
                depth = (message.fluid_pressure - float(p["atmospheric_pressure"])) / (
                    float(p["water_density"]) * float(p["gravity"])
                )
                self.filter.update_height(float(p["world_origin_depth"]) - depth)
            elif kind == "dvl":
                v = message.twist.twist.linear
                self.filter.update_dvl(np.array([v.x, v.y, v.z]))
                self.local.update_dvl(np.array([v.x, v.y, v.z]))
            elif kind == "gps" and message.status.status >= NavSatStatus.STATUS_FIX:
                east, north = geodetic_to_local(
                    message.latitude, message.longitude, float(p["datum_latitude"]), float(p["datum_longitude"])
                )
                self.filter.update_gps(east, north)

    def on_imu(self, message: Imu) -> None:
        now = stamp_ns(message.header.stamp)
        a, w, q = message.linear_acceleration, message.angular_velocity, message.orientation
        orientation = quaternion_to_matrix(np.array([q.x, q.y, q.z, q.w]))
        if not self.initialised:
            self.filter.initialise_attitude(orientation)
            self.local.initialise_attitude(orientation)
            self.initialised = True
        for f in (self.filter, self.local):
            f.predict(now * 1e-9, np.array([a.x, a.y, a.z]), np.array([w.x, w.y, w.z]))
        self.fuse_pending(now)
        self.filter.update_orientation(orientation)
        self.local.update_orientation(orientation)
        self.publish(now)

    def on_tick(self, message: JointState) -> None:
        now = stamp_ns(message.header.stamp)
        if self.published is not None and now <= self.published or not self.initialised:
            return
        self.filter.predict(now * 1e-9)  # IMU dropout: hold the last sample
        self.local.predict(now * 1e-9)
        self.fuse_pending(now)
        self.publish(now)

    def publish(self, now: int) -> None:
        self.odom_pub.publish(odometry(self.filter, now, "world"))
        self.local_pub.publish(odometry(self.local, now, "odom"))
        self.published = now


def odometry(f: NavigationFilter, now: int, frame: str) -> Odometry:
    odom = Odometry()
    odom.header.stamp, odom.header.frame_id, odom.child_frame_id = to_stamp(now), frame, "base_link"
    pose, twist = odom.pose, odom.twist
    pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = (float(v) for v in f.position)
    qx, qy, qz, qw = (float(v) for v in pin.Quaternion(f.rotation).coeffs())
    pose.pose.orientation.x, pose.pose.orientation.y, pose.pose.orientation.z, pose.pose.orientation.w = qx, qy, qz, qw
    body = f.rotation.T @ f.velocity
    twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z = (float(v) for v in body)
    twist.twist.angular.x, twist.twist.angular.y, twist.twist.angular.z = (float(v) for v in f.angular_velocity)
    covariance = np.zeros((6, 6))
    covariance[:3, :3] = f.covariance[0:3, 0:3]
    covariance[3:, 3:] = f.covariance[6:9, 6:9]
    pose.covariance = [float(v) for v in covariance.ravel()]
    velocity = np.zeros((6, 6))
    velocity[:3, :3] = f.rotation.T @ f.covariance[3:6, 3:6] @ f.rotation
    velocity[3:, 3:] = f.covariance[12:15, 12:15] + np.eye(3) * f.config.gyro_noise**2
    twist.covariance = [float(v) for v in velocity.ravel()]
    return odom


def main(args: list[str] | None = None) -> None:
    run_node(Navigation, args)
