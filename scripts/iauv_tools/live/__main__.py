"""`scripts/iauv live [PORT]`: serve the running graph (of this ROS domain) to Foxglove (iauv_tools.live.bridge).

The port is checked before anything starts: one line and exit status 2 if it is taken or cannot be
bound. SIGINT and SIGTERM stop the server. It runs at SCHED_BATCH (iauv_tools.scheduling): a viewer
never preempts the nodes it shows.
"""

from __future__ import annotations

import sys

import foxglove
import rclpy
from iauv_common.ros.executor import LeanExecutor
from iauv_common.ros.spinning import spin_until_signalled
from rclpy.parameter import Parameter

from iauv_tools.cli import build_parser
from iauv_tools.live.bridge import ClientInterest, LiveBridge
from iauv_tools.live.port import port_problem
from iauv_tools.scheduling import run_as_batch

PROG = "scripts/iauv live"


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["live", *argv])
    problem = port_problem(arguments.host, arguments.port)
    if problem:
        print(f"{PROG}: error: {problem}", file=sys.stderr)
        return 2
    if problem := run_as_batch():  # before the server's and rclpy's threads start: they inherit it
        print(f"{PROG}: {problem}", file=sys.stderr)
    interest = ClientInterest()
    server = foxglove.start_server(name="iauv", host=arguments.host, port=arguments.port, server_listener=interest)
    print(f"[live] serving the graph on ws://{arguments.host}:{server.port} (Foxglove: Open connection)", flush=True)
    rclpy.init(args=[], signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    bridge = LiveBridge(server, interest, arguments.image_rate)
    bridge.set_parameters([Parameter("use_sim_time", value=bool(arguments.use_sim_time))])
    executor = LeanExecutor()
    executor.add_node(bridge)
    try:
        spin_until_signalled(executor)
    finally:
        print(f"[live] forwarded {bridge.forwarded} messages; {len(bridge.channels)} topics advertised", flush=True)
        executor.shutdown()
        bridge.destroy_node()
        server.stop()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
