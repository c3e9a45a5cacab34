"""In-process ROS test harness: a context of its own, nodes spun by an executor thread (as tf2_ros_py's
listener test spins its nodes), and a recorder of messages."""

from __future__ import annotations

import threading
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from typing import Any

import rclpy
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile

from iauv_sim.simulator_node import Simulator


class Harness:
    def __init__(self) -> None:
        self.context = Context()
        rclpy.init(context=self.context)
        # rclpy's MultiThreadedExecutor contends for the GIL so much that lockstep ticks time out; one
        # executor thread serves every test node, and the simulator steps in a thread of its own.
        self.executor = LeanExecutor(context=self.context)
        self.nodes: list[Node] = []
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        with suppress(ExternalShutdownException):
            self.executor.spin()

    def add(self, node: Node) -> Node:
        self.executor.add_node(node)
        self.nodes.append(node)
        return node

    def remove(self, node: Node) -> None:
        self.executor.remove_node(node)
        self.nodes.remove(node)
        node.destroy_node()

    def simulator(self, **parameters: Any) -> Simulator:
        overrides = [Parameter(name, value=value) for name, value in parameters.items()]
        return self.add(Simulator(context=self.context, parameter_overrides=overrides, namespace="iauv"))

    def close(self) -> None:
        """Stop the executor thread first: a node destroyed under a running callback raises there."""
        self.executor.shutdown()
        self.thread.join(timeout=5.0)
        for node in list(self.nodes):
            self.nodes.remove(node)
            node.destroy_node()
        rclpy.try_shutdown(context=self.context)


@contextmanager
def harness() -> Iterator[Harness]:
    h = Harness()
    try:
        yield h
    finally:
        h.close()


class Recorder(Node):
    """Keeps every message received on the given topics."""

    def __init__(self, context: Context, topics: dict[str, tuple[type, QoSProfile]], namespace: str = "iauv") -> None:
        super().__init__("test_recorder", namespace=namespace, context=context)
        self.messages: dict[str, list[Any]] = defaultdict(list)
        self.lock = threading.Lock()
        for topic, (kind, qos) in topics.items():
            self.create_subscription(kind, topic, self._keep(topic), qos)

    def _keep(self, topic: str) -> Callable[[Any], None]:
        def keep(message: Any) -> None:
            with self.lock:
                self.messages[topic].append(message)

        return keep

    def get(self, topic: str) -> list[Any]:
        with self.lock:
            return list(self.messages[topic])


def run_simulator(simulator: Simulator, until: float, timeout: float = 300.0) -> None:
    """Step the simulator in a thread until sim time `until` [s]."""
    thread = threading.Thread(target=simulator.run, kwargs={"until": until}, daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        simulator.stop()
        thread.join(5.0)
        raise TimeoutError(f"the simulator did not reach {until} s of sim time within {timeout} s")


@contextmanager
def lean_node(name: str) -> Iterator[LeanNode]:
    """A lean node in a context of its own, destroyed and its context shut down afterwards."""
    context = Context()
    rclpy.init(context=context)
    node = LeanNode(name, context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def wait_for(condition: Callable[[], bool], timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return condition()


def stamp_ns(message: Any) -> int:
    return message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
