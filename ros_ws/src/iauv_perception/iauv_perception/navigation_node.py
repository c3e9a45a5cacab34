"""Navigation node: navigation/odom from gps/fix, pressure, imu/data and dvl/twist
(iauv_perception.navigation_filter), one estimate per tick, stamped with it.

At each tick it takes the IMU samples stamped at or before the tick (it waits for the tick's own,
stamped after the previous tick: stack_node's wait_for_sensors) and the slower sensors' measurements
(pressure, DVL, GPS) stamped at or before the previous tick, in stamp order (each IMU sample
predicts, the measurements up to it are fused, then its orientation), and predicts the rest of the
way to the tick: correct for our simulator, whose samples carry the tick's stamp, and for a world whose
sensors keep their own clock. A measurement is fused a tick (10 ms) after its stamp because only then
is it certainly in: messages of different topics arrive in any order. A tick without an IMU sample
(wait_for_sensors off, or realtime past the answer deadline) still gets an estimate, predicted with
the last one, so a dropout never stalls the controllers. The sensors' mounting positions come from robot_description.

Beside it, navigation/odom_local (frame `odom`, as REP-105's odom frame) is the same filter without the
absolute position fixes (GPS, pressure): IMU and DVL dead reckoning, which drifts by millimetres over a
manipulation but never jumps. The controllers use it: the object's place relative to the vehicle is
what the hand needs, and a GPS correction (sigma 1.2 m) moves the global estimate by centimetres in
seconds. On /tf the two give REP-105's chain: odom -> base_link is the local estimate, world -> odom
what the global one adds to it, so that world -> base_link is the global estimate. A filter whose
state goes non-finite is set back to its last finite state, and says so.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import TwistWithCovarianceStamped
from iauv_common import contract
from iauv_common.geodesy import geodetic_to_local
from iauv_common.geometry import homogeneous, matrix_to_quaternion
from iauv_common.parameter_files import package_defaults
from iauv_common.robot_model import RobotModel
from iauv_common.ros.conversions import odometry, rotation_of, stamp_of, transform_of_matrix, vector_of
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import RELIABLE, SENSOR
from iauv_common.ros.spinning import run_node
from iauv_common.ros.ticked_node import Tick, TickedNode
from nav_msgs.msg import Odometry
from sensor_msgs.msg import FluidPressure, Imu, NavSatFix, NavSatStatus
from tf2_msgs.msg import TFMessage

from iauv_perception.config import NavigationParameters
from iauv_perception.navigation_filter import FilterConfig, NavigationFilter

MEASUREMENT_ORDER = {"pressure": 0, "dvl": 1, "gps": 2}  # within one stamp
BACKLOG = 1000  # samples kept while no tick consumes them (before the robot's description arrives)


class Navigation(TickedNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("navigation", robot=True, **node_options)
        self.params = node_config(self, NavigationParameters, package_defaults("iauv_perception", "navigation"))
        self.filter: NavigationFilter | None = None
        self.local: NavigationFilter | None = None
        self.samples: list[tuple[int, Imu]] = []
        self.measurements: list[tuple[int, str, object]] = []
        self.odom_pub = self.create_publisher(Odometry, contract.NAVIGATION_ODOM, RELIABLE)
        self.local_pub = self.create_publisher(Odometry, contract.NAVIGATION_ODOM_LOCAL, RELIABLE)
        self.tf_pub = self.create_publisher(TFMessage, contract.TF, RELIABLE)
        self.create_subscription(Imu, contract.IMU, self.on_imu, SENSOR)
        for topic, kind, message_type in (
            (contract.PRESSURE, "pressure", FluidPressure),
            (contract.DVL, "dvl", TwistWithCovarianceStamped),
            (contract.GPS, "gps", NavSatFix),
        ):
            self.create_subscription(message_type, topic, lambda m, k=kind: self.on_measurement(k, m), SENSOR)
        self.start_ticking(sensors=("imu",))

    def on_imu(self, message: Imu) -> None:
        stamp = stamp_of(message)
        self.samples = self.samples[-BACKLOG:] + [(stamp, message)]
        self.note_sensor("imu", stamp)

    def on_measurement(self, kind: str, message: object) -> None:
        self.measurements = self.measurements[-BACKLOG:] + [(stamp_of(message), kind, message)]

    def filter_config(self, robot: RobotModel) -> FilterConfig:
        p = self.params
        return FilterConfig(
            gravity=p.gravity,
            accel_noise=p.accel_noise,
            gyro_noise=p.gyro_noise,
            accel_bias_walk=p.accel_bias_walk,
            gyro_bias_walk=p.gyro_bias_walk,
            imu_rate=p.imu_rate,
            orientation_sigma=p.orientation_sigma,
            dvl_sigma=p.dvl_sigma,
            depth_sigma=p.depth_sigma,
            gps_sigma=p.gps_sigma,
            dvl_position=robot.sensor_positions[contract.DVL_FRAME],
            pressure_position=robot.sensor_positions[contract.PRESSURE_FRAME],
            gps_position=robot.sensor_positions[contract.GPS_FRAME],
            initial_position_sigma=p.initial_position_sigma,
            initial_velocity_sigma=p.initial_velocity_sigma,
            reopen_after=p.reopen_after,
        )

    def on_robot(self, robot: RobotModel) -> None:
        if self.filter is None:
            self.reset_filters(robot)

    def reset_filters(self, robot: RobotModel) -> None:
        config = self.filter_config(robot)
        self.filter, self.local = NavigationFilter(config), NavigationFilter(config)

    def on_restart(self, keep_through: int | None) -> None:
        super().on_restart(keep_through)
        self.samples = [s for s in self.samples if keep_through is not None and s[0] <= keep_through]
        self.measurements = [m for m in self.measurements if keep_through is not None and m[0] <= keep_through]
        if self.robot is not None:
            self.reset_filters(self.robot)

    def fuse(self, until: int) -> None:
        """The measurements stamped up to `until` [ns], in stamp order, then pressure, DVL, GPS."""
        ready = sorted((m for m in self.measurements if m[0] <= until), key=lambda m: (m[0], MEASUREMENT_ORDER[m[1]]))
        self.measurements = [m for m in self.measurements if m[0] > until]
        p = self.params
        for _, kind, message in ready:
            if kind == "pressure":
                depth = (message.fluid_pressure - p.atmospheric_pressure) / (p.water_density * p.gravity)
                self.filter.update_height(p.world_origin_depth - depth)
            elif kind == "dvl":
                velocity = vector_of(message.twist.twist.linear)
                self.filter.update_dvl(velocity)
                self.local.update_dvl(velocity)
            elif kind == "gps" and message.status.status >= NavSatStatus.STATUS_FIX:
                east, north = geodetic_to_local(
                    message.latitude, message.longitude, p.datum_latitude, p.datum_longitude
                )
                self.filter.update_gps(east, north)

    def answer(self, tick: Tick) -> None:
        # The slower sensors' measurements are fused a tick after their stamp: by then every one of
        # them is in (the tick's own might not be, on another topic than the tick), so that the
        # estimate of a tick never depends on which message the middleware delivered first.
        cutoff = self.sync.previous if self.sync.previous is not None else -1
        if self.filter.time is not None:
            self.fuse(cutoff)
        samples = sorted((s for s in self.samples if s[0] <= tick.stamp), key=lambda s: s[0])
        self.samples = [s for s in self.samples if s[0] > tick.stamp]
        for stamp, message in samples:
            orientation = rotation_of(message.orientation)
            if self.filter.time is None and np.all(np.isfinite(orientation)):
                self.filter.initialise_attitude(orientation)
                self.local.initialise_attitude(orientation)
            specific_force, rate = vector_of(message.linear_acceleration), vector_of(message.angular_velocity)
            for f in (self.filter, self.local):
                f.predict(stamp * 1e-9, specific_force, rate)
            self.fuse(min(stamp, cutoff))
            self.filter.update_orientation(orientation)
            self.local.update_orientation(orientation)
        if self.filter.time is None:
            return  # no IMU sample yet: nothing to estimate from
        for f in (self.filter, self.local):
            f.predict(tick.time)  # the rest of the way to the tick, with the last sample
        self.fuse(cutoff)
        for name, f in (("navigation/odom", self.filter), ("navigation/odom_local", self.local)):
            if f.guard():
                self.get_logger().error(
                    f"{name}: the filter went non-finite at {tick.time:.2f} s and was set back to its last "
                    f"finite state (reset {f.resets})"
                )
        self.local_pub.publish(estimate(self.local, tick.stamp, contract.ODOM))
        self.odom_pub.publish(estimate(self.filter, tick.stamp, contract.WORLD))
        tf = transforms(self.filter, self.local, tick.stamp)
        self.off_path(lambda: self.tf_pub.publish(tf))


def transforms(world: NavigationFilter, odom: NavigationFilter, now: int) -> TFMessage:
    """REP-105 on /tf: world -> odom (world_T_base @ inv(odom_T_base)) and odom -> base_link."""
    world_base = homogeneous(world.rotation, world.position)
    odom_base = homogeneous(odom.rotation, odom.position)
    world_odom = world_base @ np.linalg.inv(odom_base)
    return TFMessage(
        transforms=[
            transform_of_matrix(now, contract.WORLD, contract.ODOM, world_odom),
            transform_of_matrix(now, contract.ODOM, contract.BASE_LINK, odom_base),
        ]
    )


def estimate(f: NavigationFilter, now: int, frame: str) -> Odometry:
    """A filter's estimate: pose in `frame`, twist in base_link, with their covariances."""
    message = odometry(
        now,
        frame,
        contract.BASE_LINK,
        f.position,
        matrix_to_quaternion(f.rotation),
        f.rotation.T @ f.velocity,
        f.angular_velocity,
    )
    covariance = np.zeros((6, 6))
    covariance[:3, :3] = f.covariance[0:3, 0:3]
    covariance[3:, 3:] = f.covariance[6:9, 6:9]
    message.pose.covariance = [float(v) for v in covariance.ravel()]
    velocity = np.zeros((6, 6))
    velocity[:3, :3] = f.rotation.T @ f.covariance[3:6, 3:6] @ f.rotation
    velocity[3:, 3:] = f.covariance[12:15, 12:15] + np.eye(3) * f.config.gyro_noise**2
    message.twist.covariance = [float(v) for v in velocity.ravel()]
    return message


def main(args: list[str] | None = None) -> None:
    run_node(Navigation, args, "navigation")
