"""Conversions between ROS messages and the numpy / Pinocchio values of the pure modules."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, Transform, TransformStamped, Vector3
from nav_msgs.msg import Odometry
from numpy.typing import NDArray

from iauv_common.geometry import matrix_to_quaternion, placement, position_and_quaternion, quaternion_to_matrix
from iauv_msgs.msg import GraspPlan

Array = NDArray[np.float64]


def stamp_ns(stamp: Time) -> int:
    """A builtin_interfaces/Time as integer nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def stamp_of(message: Any) -> int:
    """The header stamp of a message [ns]."""
    return stamp_ns(message.header.stamp)


def to_stamp(nanoseconds: int) -> Time:
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def vector_of(message: Point | Vector3) -> Array:
    return np.array([message.x, message.y, message.z])


def quaternion_of(message: Quaternion) -> Array:
    """(x, y, z, w)."""
    return np.array([message.x, message.y, message.z, message.w])


def se3_of(pose: Pose) -> pin.SE3:
    """A geometry_msgs pose as a Pinocchio placement."""
    return placement(vector_of(pose.position), quaternion_of(pose.orientation))


def twist_of(message: Odometry) -> Array:
    """[v; w] of an Odometry's twist."""
    t = message.twist.twist
    return np.concatenate([vector_of(t.linear), vector_of(t.angular)])


def set_xyz(target: Point | Vector3, values: Array) -> None:
    """Fill a Point or Vector3 in place (cheaper than building a message each tick)."""
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def set_quaternion(target: Quaternion, values: Array) -> None:
    target.x, target.y, target.z, target.w = (float(v) for v in values)


def set_pose(target: Pose, position: Array, orientation: Array) -> None:
    """Fill a Pose from a position [m] and a quaternion (x, y, z, w)."""
    set_xyz(target.position, position)
    set_quaternion(target.orientation, orientation)


def set_pose_from(target: Pose, pose: pin.SE3) -> None:
    set_pose(target, pose.translation, matrix_to_quaternion(pose.rotation))


def transform_stamped(time_ns: int, parent: str, child: str, position: Array, orientation: Array) -> TransformStamped:
    """The pose of `child` in `parent` as tf carries it: position [m], quaternion (x, y, z, w)."""
    message = TransformStamped()
    message.header.frame_id, message.child_frame_id = parent, child
    refill_transform(message, to_stamp(time_ns), position, orientation)
    return message


def refill_transform(message: TransformStamped, stamp: Time, position: Array, orientation: Array) -> None:
    """A kept TransformStamped, its frames as they are, at `stamp` with this position [m] and quaternion
    (x, y, z, w): a message filled in place costs about a quarter of a new one (its header, transform
    and their parts are Python objects, each made through its setters)."""
    message.header.stamp = stamp
    set_transform(message.transform, position, orientation)


def set_transform(target: Transform, position: Array, orientation: Array) -> None:
    set_xyz(target.translation, position)
    set_quaternion(target.rotation, orientation)


def transform_of_matrix(time_ns: int, parent: str, child: str, matrix: Array) -> TransformStamped:
    """transform_stamped from a 4x4 homogeneous transform."""
    return transform_stamped(time_ns, parent, child, *position_and_quaternion(matrix))


def vector3(values: Array) -> Vector3:
    return Vector3(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def point(values: Array) -> Point:
    return Point(x=float(values[0]), y=float(values[1]), z=float(values[2]))


def odometry(
    time_ns: int,
    frame: str,
    child: str,
    position: Array,
    orientation: Array,
    linear: Array,
    angular: Array,
    message: Odometry | None = None,
) -> Odometry:
    """An Odometry (pose in `frame`, twist as given); fills `message` in place when given."""
    message = message or Odometry()
    message.header.stamp = to_stamp(time_ns)
    message.header.frame_id = frame
    message.child_frame_id = child
    set_pose(message.pose.pose, position, orientation)
    set_xyz(message.twist.twist.linear, linear)
    set_xyz(message.twist.twist.angular, angular)
    return message


def rotation_of(orientation: Quaternion) -> Array:
    """The rotation matrix of a geometry_msgs quaternion."""
    return quaternion_to_matrix(quaternion_of(orientation))


def plan_contacts(message: GraspPlan) -> tuple[Array, Array]:
    """The contact points and normals of a grasp plan, (3, 3) each, in its header's frame."""
    return (
        np.array([vector_of(c.position) for c in message.contacts]),
        np.array([vector_of(c.normal) for c in message.contacts]),
    )
