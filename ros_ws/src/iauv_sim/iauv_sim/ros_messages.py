"""Conversions between the model's numpy outputs and ROS messages of the contract."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from nav_msgs.msg import Odometry
from numpy.typing import NDArray
from sensor_msgs.msg import CameraInfo, Image, JointState

from iauv_msgs.msg import Contact as ContactMsg
from iauv_msgs.msg import ContactArray
from iauv_sim.physics.model import Contact, RigidBodyState

Array = NDArray[np.float64]


def stamp(nanoseconds: int) -> Time:
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def point(values: Array) -> Point:
    return Point(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def vector(values: Array) -> Vector3:
    return Vector3(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def quaternion(values: Array) -> Quaternion:
    return Quaternion(x=float(values[0]), y=float(values[1]), z=float(values[2]), w=float(values[3]))


def pose(position: Array, orientation: Array) -> Pose:
    return Pose(position=point(position), orientation=quaternion(orientation))


def set_xyz(target: Point | Vector3, values: Array) -> None:
    """Fill a Point or Vector3 in place (cheaper than building a message each tick)."""
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def set_pose(target: Pose, position: Array, orientation: Array) -> None:
    set_xyz(target.position, position)
    q = target.orientation
    q.x, q.y, q.z, q.w = float(orientation[0]), float(orientation[1]), float(orientation[2]), float(orientation[3])


def quaternion_to_matrix(q: Array) -> Array:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def odometry(
    time_ns: int,
    frame: str,
    child: str,
    state: RigidBodyState,
    twist_in_world: bool = False,
    message: Odometry | None = None,
) -> Odometry:
    """Pose in `frame`; twist in the child (body) frame, or in `frame` when twist_in_world. Fills
    `message` in place when given."""
    message = message or Odometry()
    message.header.stamp = stamp(time_ns)
    message.header.frame_id = frame
    message.child_frame_id = child
    set_pose(message.pose.pose, state.position, state.orientation)
    linear, angular = state.linear_velocity, state.angular_velocity
    if twist_in_world:
        rotation = quaternion_to_matrix(state.orientation)
        linear, angular = rotation @ linear, rotation @ angular
    set_xyz(message.twist.twist.linear, linear)
    set_xyz(message.twist.twist.angular, angular)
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
    message.header.stamp = stamp(time_ns)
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
    message.header.stamp = stamp(time_ns)
    message.name = list(names)
    message.position = [float(v) for v in positions]
    message.velocity = [float(v) for v in velocities]
    message.effort = [float(v) for v in efforts]
    return message


def image(time_ns: int, frame: str, pixels: NDArray[np.uint8]) -> Image:
    message = Image()
    message.header.stamp = stamp(time_ns)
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
    message.header.stamp = stamp(time_ns)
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
