"""The message definitions every bag, recorder and live view needs: ROS 2 Jazzy's types, ours from the
installed iauv_msgs (and the workspace's tf2_msgs) .msg files. Pure (rosbags' typestore).

A bag's MCAP schemas and a Foxglove channel's schema both hold the full ros2msg definition of a type,
its dependencies included (`ros2msg_definition`).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

WORKSPACE_MESSAGE_PACKAGES = ("iauv_msgs", "tf2_msgs")


@cache
def stack_typestore() -> Typestore:
    """ROS 2 Jazzy's types plus every message of the workspace's message packages."""
    store = get_typestore(Stores.ROS2_JAZZY)
    definitions = {}
    for package in WORKSPACE_MESSAGE_PACKAGES:
        try:
            share = Path(get_package_share_directory(package))
        except PackageNotFoundError:
            continue
        for path in sorted((share / "msg").glob("*.msg")):
            definitions.update(get_types_from_msg(path.read_text(), f"{package}/msg/{path.stem}"))
    store.register(definitions)
    return store


def ros2msg_definition(msgtype: str) -> str:
    """The full ros2msg text of a type such as sensor_msgs/msg/Image (its dependencies appended as
    MCAP's ros2msg schema encoding has them)."""
    text, _ = stack_typestore().generate_msgdef(msgtype, ros_version=2)
    return text


def known(msgtype: str) -> bool:
    return msgtype in stack_typestore().fielddefs
