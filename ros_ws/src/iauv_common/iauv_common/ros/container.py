"""A node container: several nodes in one process and one executor, as a ROS 2 component container
hosts components (`scripts/iauv run iauv_common container MODULE:CLASS ... [--ros-args ...]`).

The nodes share the process's ROS arguments: a namespace remap applies to all of them, and a
--params-file entry applies to the node whose fully qualified name it carries. Messages between them
still go through the middleware (rclpy has no intra-process transport), but in one participant and
without a process switch; docs/architecture.md gives the measured difference. Their subscriptions to
one topic with one type and QoS share one reader (iauv_common.ros.shared_subscriptions): the five
ticked nodes' joint_states, say, are taken and converted once. With use_sim_time the nodes share one
/clock subscription (share_sim_time): each of its own would deserialise every tick's /clock once more.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.time_source import TimeSource
from rclpy.utilities import remove_ros_args

from iauv_common.ros import shared_subscriptions
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.spinning import flush_publishers, init_node_process, report_configuration_error
from iauv_common.validation import ConfigurationError


def node_factory(spec: str) -> Callable[[], Node]:
    """The node class named `package.module:Class`."""
    module, _, name = spec.partition(":")
    if not module or not name:
        raise ValueError(f"{spec!r}: expected package.module:Class")
    return getattr(importlib.import_module(module), name)


def share_sim_time(nodes: list[Node]) -> TimeSource | None:
    """Drive every node's clock from one /clock subscription (on the first node) when the nodes use sim
    time; their own time sources then stand down (their use_sim_time parameter reads false)."""
    if not nodes or not nodes[0].get_parameter("use_sim_time").value:
        return None
    for node in nodes:
        node.set_parameters([Parameter("use_sim_time", value=False)])
    source = TimeSource(node=nodes[0])
    for node in nodes:
        source.attach_clock(node.get_clock())
    source.ros_time_is_active = True
    return source


def main(args: list[str] | None = None) -> None:
    argv = list(sys.argv if args is None else args)
    specs = remove_ros_args(argv)[1:]
    if not specs:
        print("usage: container package.module:Class ... [--ros-args ...]", file=sys.stderr)
        raise SystemExit(2)
    try:
        factories = [node_factory(spec) for spec in specs]
    except (ValueError, ImportError, AttributeError) as error:
        print(f"container: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    init_node_process(argv)
    shared_subscriptions.enable()
    nodes: list[Node] = []
    executor = LeanExecutor()
    try:
        for factory in factories:
            nodes.append(factory())
            executor.add_node(nodes[-1])
        clock = share_sim_time(nodes)  # noqa: F841 - kept alive while the nodes spin
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ConfigurationError as error:
        report_configuration_error(getattr(factories[len(nodes)], "__name__", "node"), error)
        raise SystemExit(2) from None
    finally:
        if rclpy.ok():
            executor.run_deferred()  # what the last tick left to publish off the critical path
        flush_publishers(nodes)
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
