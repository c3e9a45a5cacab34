"""The simulator's messages of the contract, built from the models' numpy outputs (docs/interfaces.md)."""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from iauv_common.ros.conversions import set_quaternion, set_xyz, to_stamp
from numpy.typing import NDArray
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix, NavSatStatus

from iauv_msgs.msg import Contact as ContactMsg
from iauv_msgs.msg import ContactArray
from iauv_sim.physics.model import Contact
from iauv_sim.sensors.measurements import GpsFix, ImuSample

Array = NDArray[np.float64]


def diagonal_covariance(sigma: float, size: int = 3) -> list[float]:
    """Row-major covariance of independent axes of one sigma."""
    return [float(v) for v in np.diag([sigma**2] * size).ravel()]


def imu(time_ns: int, frame: str, sample: ImuSample, covariances: tuple[list[float], list[float], list[float]]) -> Imu:
    """sensor_msgs/Imu: orientation, mean rate and mean specific force over the sample period (REP-145);
    covariances of orientation, rate and acceleration."""
    message = Imu()
    message.header.stamp, message.header.frame_id = to_stamp(time_ns), frame
    set_quaternion(message.orientation, sample.orientation)
    set_xyz(message.angular_velocity, sample.angular_velocity)
    set_xyz(message.linear_acceleration, sample.linear_acceleration)
    (
        message.orientation_covariance,
        message.angular_velocity_covariance,
        message.linear_acceleration_covariance,
    ) = covariances
    return message


def pressure(time_ns: int, frame: str, pascal: float, variance: float) -> FluidPressure:
    message = FluidPressure(fluid_pressure=pascal, variance=variance)
    message.header.stamp, message.header.frame_id = to_stamp(time_ns), frame
    return message


def dvl(time_ns: int, frame: str, velocity: Array, sigma: float) -> TwistWithCovarianceStamped:
    """Velocity over ground in the DVL frame; the angular part is not measured (covariance -1 on its
    diagonal, as REP-145 marks an unknown block)."""
    message = TwistWithCovarianceStamped()
    message.header.stamp, message.header.frame_id = to_stamp(time_ns), frame
    set_xyz(message.twist.twist.linear, velocity)
    covariance = np.zeros((6, 6))
    covariance[:3, :3] = np.eye(3) * sigma**2
    covariance[3:, 3:] = -np.eye(3)
    message.twist.covariance = [float(v) for v in covariance.ravel()]
    return message


def gps(time_ns: int, frame: str, fix: GpsFix) -> NavSatFix:
    message = NavSatFix()
    message.header.stamp, message.header.frame_id = to_stamp(time_ns), frame
    message.status.service = NavSatStatus.SERVICE_GPS
    if fix.has_fix:
        message.status.status = NavSatStatus.STATUS_FIX
        message.latitude, message.longitude, message.altitude = fix.latitude, fix.longitude, fix.altitude
        message.position_covariance = [float(v) for v in fix.covariance.ravel()]
        message.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    else:
        message.status.status = NavSatStatus.STATUS_NO_FIX
        message.latitude = message.longitude = message.altitude = float("nan")
        message.position_covariance_type = NavSatFix.COVARIANCE_TYPE_UNKNOWN
    return message


def wrench(time_ns: int, frame: str, values: Array) -> WrenchStamped:
    """A fingertip's contact wrench [f, tau] in its own frame."""
    message = WrenchStamped()
    message.header.stamp, message.header.frame_id = to_stamp(time_ns), frame
    set_xyz(message.wrench.force, values[:3])
    set_xyz(message.wrench.torque, values[3:])
    return message


CONTACT_KINDS = {
    "LATERAL": ContactMsg.KIND_LATERAL,
    "EDGE": ContactMsg.KIND_EDGE,
    "BASE": ContactMsg.KIND_BASE,
    "FLOOR_BASE": ContactMsg.KIND_FLOOR_BASE,
    "FLOOR_EDGE": ContactMsg.KIND_FLOOR_EDGE,
    "FLOOR_SPHERE": ContactMsg.KIND_FLOOR_SPHERE,
}


def contact_array(
    time_ns: int, frame: str, contacts: list[Contact], message: ContactArray | None = None
) -> ContactArray:
    """Every active contact; fills `message` in place when given, reusing its Contact entries."""
    message = message or ContactArray()
    message.header.stamp = to_stamp(time_ns)
    message.header.frame_id = frame
    pool = list(message.contacts)
    while len(pool) < len(contacts):
        pool.append(ContactMsg())
    for entry, c in zip(pool, contacts, strict=False):
        entry.kind = CONTACT_KINDS[c.kind.name]
        entry.body_a, entry.body_b = c.body_a, c.body_b
        set_xyz(entry.point_a, c.point_a)
        set_xyz(entry.point_b, c.point_b)
        set_xyz(entry.normal, c.normal)
        entry.penetration, entry.normal_force = float(c.penetration), float(c.normal_force)
        set_xyz(entry.tangential_force, c.tangential_force)
        set_xyz(entry.force, c.force)
        set_xyz(entry.sliding_velocity, c.sliding_velocity)
    message.contacts = pool[: len(contacts)]
    return message


def joint_state(time_ns: int, names: list[str], positions: Array, velocities: Array, efforts: Array) -> JointState:
    message = JointState()
    message.header.stamp = to_stamp(time_ns)
    message.name = list(names)
    message.position = [float(v) for v in positions]
    message.velocity = [float(v) for v in velocities]
    message.effort = [float(v) for v in efforts]
    return message


def image(time_ns: int, frame: str, pixels: NDArray[np.uint8]) -> Image:
    message = Image()
    message.header.stamp = to_stamp(time_ns)
    message.header.frame_id = frame
    message.height, message.width = int(pixels.shape[0]), int(pixels.shape[1])
    message.encoding = "rgb8"
    message.is_bigendian = 0
    message.step = message.width * 3
    message.data = pixels.tobytes()
    return message


def camera_info(time_ns: int, frame: str, width: int, height: int, intrinsics: Array) -> CameraInfo:
    """Ideal pinhole: k and p filled, no distortion (plumb_bob with d = 0)."""
    message = CameraInfo()
    message.header.stamp = to_stamp(time_ns)
    message.header.frame_id = frame
    message.width, message.height = width, height
    message.distortion_model = "plumb_bob"
    message.d = [0.0] * 5
    message.k = [float(v) for v in intrinsics.ravel()]
    message.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    projection = np.zeros((3, 4))
    projection[:, :3] = intrinsics
    message.p = [float(v) for v in projection.ravel()]
    return message
