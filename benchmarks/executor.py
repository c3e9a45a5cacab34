"""What an executor costs per message: a node with as many subscriptions as the recorder has (one QoS
event handler each, as iauv_common.ros.lean_node makes them) spun by rclpy's SingleThreadedExecutor
and by iauv_common.ros.executor.LeanExecutor, while another process publishes one small message on each
topic in turn at the stack's rate (each message its own wake-up, the worst case); the figure is the
spinning thread's CPU time per message received.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading
import time
from contextlib import suppress

import rclpy
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.lean_node import LeanNode
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from std_msgs.msg import Int32

TOPICS = 37  # the recorder's subscriptions in a mission
RATE = 100.0  # [Hz] messages per topic
DURATION = 5.0  # [s] of publishing per executor

PUBLISHER = textwrap.dedent(
    f"""
    import time
    import rclpy
    from std_msgs.msg import Int32
    rclpy.init()
    node = rclpy.create_node("executor_bench_source")
    publishers = [node.create_publisher(Int32, f"executor_bench_{{i}}", 10) for i in range({TOPICS})]
    deadline = time.monotonic() + 30.0
    while any(p.get_subscription_count() == 0 for p in publishers) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    spacing = 1.0 / ({RATE} * {TOPICS})
    start = time.monotonic()
    sent = 0
    while time.monotonic() - start < {DURATION}:
        publishers[sent % {TOPICS}].publish(Int32(data=sent))
        sent += 1
        time.sleep(max(0.0, start + sent * spacing - time.monotonic()))
    """
)


def cpu_per_message(make_executor: type) -> float:
    """The spinning thread's CPU time per message received [us]."""
    context = Context()
    rclpy.init(context=context)
    node = LeanNode("executor_bench", context=context)
    received = [0]
    cpu = [0.0]

    def count(_message: Int32) -> None:
        received[0] += 1

    for i in range(TOPICS):
        node.create_subscription(Int32, f"executor_bench_{i}", count, 10)
    executor = make_executor(context=context)
    executor.add_node(node)

    def spin() -> None:
        start = time.thread_time()
        with suppress(ExternalShutdownException):
            while context.ok():
                executor.spin_once(timeout_sec=0.2)
                cpu[0] = time.thread_time() - start

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    subprocess.run([sys.executable, "-c", PUBLISHER], check=True, timeout=120)
    time.sleep(0.5)
    spent, messages = cpu[0], received[0]
    executor.shutdown(timeout_sec=5.0)
    rclpy.try_shutdown(context=context)
    thread.join(5.0)
    node.destroy_node()
    return 1e6 * spent / max(1, messages)


def run() -> dict[str, float]:
    return {
        f"SingleThreadedExecutor, {TOPICS} subscriptions: CPU per message [us]": cpu_per_message(
            SingleThreadedExecutor
        ),
        f"LeanExecutor, {TOPICS} subscriptions: CPU per message [us]": cpu_per_message(LeanExecutor),
    }
