"""Two processes for shutdown tests (tests/common/test_spinning.py): a publisher that sends a burst of
reliable messages when told to on stdin and then spins as a node of the stack does (run_node), and a
reader that counts them.

`python -m tests.support.burst publish N [FLUSH_TIMEOUT]`: prints "started" once its node exists; once a
reader is there, publishes priming messages (stamp seconds -1) every 50 ms until the first line on stdin,
then N JointState messages (stamp seconds 0 to N - 1), prints "published N", and spins until SIGINT or
SIGTERM; then it waits for its reader at most FLUSH_TIMEOUT seconds (run_node's default if not given).
`python -m tests.support.burst count`: prints "primed" at the first priming message (the reader has
matched the writer too: a writer that sees its reader may still be unknown to it, and what it
sends then is not taken), counts the burst, and prints the count when interrupted.
"""

from __future__ import annotations

import contextlib
import sys
import threading

import rclpy
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.qos import RELIABLE
from iauv_common.ros.spinning import FLUSH_TIMEOUT, init_node_process, run_node
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

TOPIC = "burst"
PRIMING = -1  # stamp seconds of the messages before the burst


class BurstPublisher(Node):
    def __init__(self, count: int) -> None:
        super().__init__("burst_publisher")
        print("started", flush=True)  # rclpy initialised, signal handlers in place
        self.count = count
        self.publisher = self.create_publisher(JointState, TOPIC, RELIABLE)
        self.go = threading.Event()
        threading.Thread(target=self.burst_on_request, daemon=True).start()
        threading.Thread(target=lambda: (sys.stdin.readline(), self.go.set()), daemon=True).start()

    def burst_on_request(self) -> None:
        message = JointState(name=[f"joint_{i}" for i in range(13)], position=[0.0] * 13)
        message.header.stamp.sec = PRIMING
        while not self.go.wait(0.05):
            if self.count_subscribers(TOPIC) > 0:
                self.publisher.publish(message)
        for second in range(self.count):
            message.header.stamp.sec = second
            self.publisher.publish(message)
        print(f"published {self.count}", flush=True)


def count() -> None:
    # Spun as the stack's nodes are (bounded waits, their own signal handlers). With rclpy.spin, whose
    # wait nothing wakes once the publisher has gone, the reader did not exit within 30 s of its SIGINT
    # in a fresh-clone run beside a campaign (nor print its count).
    init_node_process()
    node = rclpy.create_node("burst_reader")
    received = []

    def take(message: JointState) -> None:
        if message.header.stamp.sec != PRIMING:
            received.append(message.header.stamp.sec)
        elif not received and not primed.is_set():
            primed.set()
            print("primed", flush=True)

    primed = threading.Event()
    node.create_subscription(JointState, TOPIC, take, QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    executor = LeanExecutor()
    executor.add_node(node)
    with contextlib.suppress(KeyboardInterrupt, ExternalShutdownException):
        executor.spin()
    print(f"received {len(received)}", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "publish":
        timeout = float(sys.argv[3]) if len(sys.argv) > 3 else FLUSH_TIMEOUT
        run_node(lambda: BurstPublisher(int(sys.argv[2])), name="burst_publisher", flush_timeout=timeout)
    else:
        count()
