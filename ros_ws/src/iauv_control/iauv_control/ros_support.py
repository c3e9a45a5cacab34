"""What every node of the stack (perception and control) shares: parameters from YAML, QoS, stamps,
and the ros2/demos-style main loop. The simulator keeps its own: the stack never imports it."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import rclpy
import yaml
from ament_index_python.packages import get_package_share_directory
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Quaternion, Vector3
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from iauv_msgs.msg import GraspPlan

# Sensors (and joint_states) are read best-effort, which matches both best-effort and reliable publishers
# of any simulator; the stack's own topics and the commands are reliable; latched data transient local.
SENSOR = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST)
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def config_file(package: str, name: str) -> Path:
    return Path(get_package_share_directory(package)) / "config" / f"{name}.yaml"


def load_defaults(package: str, name: str) -> dict[str, Any]:
    """The ros__parameters of a package's config/<name>.yaml."""
    with open(config_file(package, name)) as handle:
        document = yaml.safe_load(handle)
    for entry in document.values():
        if isinstance(entry, dict) and "ros__parameters" in entry:
            return entry["ros__parameters"]
    raise ValueError(f"{package}/config/{name}.yaml has no ros__parameters")


def _flatten(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def declare_defaults(node: Node, defaults: dict[str, Any]) -> dict[str, Any]:
    """Declare each leaf of the nested `defaults` as a parameter and return the nested values in force."""
    descriptor = ParameterDescriptor(dynamic_typing=True)
    values: dict[str, Any] = {}
    for name, default in _flatten(defaults).items():
        node.declare_parameter(name, default, descriptor)
        node_value = node.get_parameter(name).value
        cursor = values
        *parents, leaf = name.split(".")
        for part in parents:
            cursor = cursor.setdefault(part, {})
        cursor[leaf] = node_value
    return values


def stamp_ns(stamp: Time) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def to_stamp(nanoseconds: int) -> Time:
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def vector_of(message: Point | Vector3) -> np.ndarray:
    return np.array([message.x, message.y, message.z])


def quaternion_of(message: Quaternion) -> np.ndarray:
    return np.array([message.x, message.y, message.z, message.w])


def se3_of(position: Point, orientation: Quaternion) -> pin.SE3:
    """A geometry_msgs position and orientation as a Pinocchio placement."""
    q = quaternion_of(orientation)
    return pin.SE3(pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix(), vector_of(position))


def plan_contacts(message: GraspPlan) -> tuple[np.ndarray, np.ndarray]:
    """The contact points and normals of a grasp plan, (3, 3) each, in its header's frame."""
    return (
        np.array([vector_of(c.position) for c in message.contacts]),
        np.array([vector_of(c.normal) for c in message.contacts]),
    )


def run_node(factory: Callable[[], Node], args: list[str] | None = None) -> None:
    """rclpy.init, spin the node, and shut down cleanly on Ctrl-C or an external shutdown (ros2/demos)."""
    rclpy.init(args=args)
    node = None
    try:
        node = factory()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
