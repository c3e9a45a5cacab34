"""Running nodes: the ros2/demos main loop, an executor thread beside a node's own loop, the fatal
configuration error."""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from iauv_common.ros.executor import LeanExecutor
from iauv_common.validation import ConfigurationError


def report_configuration_error(name: str, error: ConfigurationError) -> None:
    """One line per problem on stderr, as `scripts/iauv` prints configuration errors."""
    for problem in error.problems:
        print(f"{name}: bad configuration: {problem}", file=sys.stderr)


def run_node(factory: Callable[[], Node], args: list[str] | None = None, name: str = "node") -> None:
    """rclpy.init, spin the node, and shut down cleanly on Ctrl-C or an external shutdown (ros2/demos).
    A node whose parameters fail their schema exits with status 2 and one line per problem."""
    rclpy.init(args=args)
    node = None
    try:
        node = factory()
        executor = LeanExecutor()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ConfigurationError as error:
        report_configuration_error(name, error)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def spin_in_background(node: Node) -> tuple[LeanExecutor, threading.Thread]:
    """Serve the node's subscriptions in a thread (while the node runs a loop of its own)."""
    executor = LeanExecutor(context=node.context)
    executor.add_node(node)

    def spin() -> None:
        with contextlib.suppress(ExternalShutdownException):
            executor.spin()

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    return executor, thread


def spin_until_signalled(executor: LeanExecutor, keep_going: Callable[[], bool] = lambda: True) -> None:
    """Spin until SIGINT or SIGTERM, or until `keep_going()` is false (a tool's main loop: the
    signals only end the loop, so the caller's clean-up runs in its own frame)."""
    stop = threading.Event()
    for number in (signal.SIGTERM, signal.SIGINT):
        signal.signal(number, lambda *_: stop.set())
    with contextlib.suppress(ExternalShutdownException):
        while not stop.is_set() and keep_going():
            executor.spin_once(timeout_sec=0.1)
