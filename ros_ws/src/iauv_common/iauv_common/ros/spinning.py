"""Running nodes: the ros2/demos main loop, an executor thread beside a node's own loop, the fatal
configuration error, and a shutdown that delivers what was published.

A process that exits takes with it what its readers have not read yet: over shared memory a message
is a reference into the writer's segment, and a reliable writer that is gone repairs nothing. A
recorder running behind by half a second under load lost the simulator's last 9 to 42 ticks that way
in 3 missions of 300 (docs/results.md). So a node process starts without rclpy's signal handlers
(which shut the context down at once, and with it every publisher), turns SIGINT and SIGTERM into
KeyboardInterrupt, and before its nodes are destroyed waits until each reliable publisher's readers
have acknowledged everything (`flush_publishers`), for at most FLUSH_TIMEOUT."""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
from collections.abc import Callable

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from iauv_common.ros.executor import LeanExecutor
from iauv_common.validation import ConfigurationError


def report_configuration_error(name: str, error: ConfigurationError) -> None:
    """One line per problem on stderr, as `scripts/iauv` prints configuration errors."""
    for problem in error.problems:
        print(f"{name}: bad configuration: {problem}", file=sys.stderr)


FLUSH_TIMEOUT = 2.0  # [s] at shutdown, how long a process's publishers wait for their readers in all


def interrupt(*_: object) -> None:
    """SIGINT or SIGTERM: KeyboardInterrupt in the main thread, once (a second signal, as a launcher
    escalating sends, must not cut the flush and the clean-up short; SIGKILL still ends the process)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise KeyboardInterrupt


def init_node_process(args: list[str] | None = None) -> None:
    """rclpy.init for a node's process: the context stays valid after a signal, so that the publishers
    can still be flushed (module docstring). No wait of iauv_common.ros.executor outlasts its event poll,
    so the signal reaches the main thread within half a second even when nothing arrives."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, interrupt)
    signal.signal(signal.SIGTERM, interrupt)


def flush_publishers(nodes: list[Node], timeout: float = FLUSH_TIMEOUT) -> list[str]:
    """Wait until every reliable publisher of `nodes` has had all it published acknowledged by each of
    its readers, for at most `timeout` [s] in all; the topics still unacknowledged then (a reader that
    stalls, or died), each logged as a warning by its node."""
    deadline = time.monotonic() + timeout
    pending: list[str] = []
    for node in nodes:
        if not node.context.ok():
            continue
        unacknowledged = [
            publisher.topic_name
            for publisher in node.publishers
            if publisher.qos_profile.reliability == ReliabilityPolicy.RELIABLE
            and not publisher.wait_for_all_acked(Duration(seconds=max(0.0, deadline - time.monotonic())))
        ]
        if unacknowledged:
            node.get_logger().warning(
                f"shutting down with messages not yet acknowledged by every reader on {', '.join(unacknowledged)}"
            )
        pending += unacknowledged
    return pending


def run_node(
    factory: Callable[[], Node], args: list[str] | None = None, name: str = "node", flush_timeout: float = FLUSH_TIMEOUT
) -> None:
    """Initialise (init_node_process), spin the node, and shut down cleanly on Ctrl-C, SIGTERM or an
    external shutdown (ros2/demos), its publishers flushed first (for at most `flush_timeout` [s]). A
    node whose parameters fail their schema exits with status 2 and one line per problem."""
    init_node_process(args)
    node = None
    executor = LeanExecutor()
    try:
        node = factory()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ConfigurationError as error:
        report_configuration_error(name, error)
        raise SystemExit(2) from None
    finally:
        if node is not None:
            if node.context.ok():
                executor.run_deferred()  # what the last tick left to publish off the critical path
            flush_publishers([node], flush_timeout)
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
