"""The rosbag2 MCAP layout the recorder writes, and the message definitions every bag needs.

A bag is a folder with metadata.yaml (rosbag2 version 9, storage `mcap`, serialization `cdr`) and one
.mcap file whose schemas hold the full ros2msg definitions (dependencies included), ours from the
installed iauv_msgs .msg files. Log time of each message = the recorder's ROS clock when it received it:
sim time (from /clock) when the recorder runs with use_sim_time, else wall time.
"""

from __future__ import annotations

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore


def stack_typestore() -> Typestore:
    """ROS 2 Jazzy's types plus every message of iauv_msgs, from the installed .msg files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    definitions = {}
    for path in sorted((Path(get_package_share_directory("iauv_msgs")) / "msg").glob("*.msg")):
        definitions.update(get_types_from_msg(path.read_text(), f"iauv_msgs/msg/{path.stem}"))
    store.register(definitions)
    return store
