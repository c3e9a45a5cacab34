"""`scripts/iauv conformance`: check a running simulator against contract v2 (docs/interfaces.md).

The probe (iauv_tools.conformance.probe) plays the stack for --duration wall seconds from the first
tick: it starts the simulator with the handshake, answers its ticks, delays one answer (lockstep) and
sends one non-finite command; then every item is printed with its measured figure
(iauv_tools.conformance.checks). Exit status 0 when every checked item passes, 1 otherwise, 2 on bad
input or when no simulator shows up within --wait seconds.
"""

from __future__ import annotations

import sys
import time

import rclpy
from iauv_common.ros.executor import LeanExecutor

from iauv_tools.cli import build_parser
from iauv_tools.conformance.checks import SENSORS, judge
from iauv_tools.conformance.probe import Probe

PROG = "scripts/iauv conformance"


def parse_rates(values: list[str]) -> dict[str, float]:
    rates = {}
    for value in values:
        topic, _, hz = value.partition("=")
        if topic not in SENSORS:
            raise ValueError(f"--rate {value}: {topic!r} is none of {', '.join(SENSORS)}")
        try:
            rates[topic] = float(hz)
        except ValueError:
            raise ValueError(f"--rate {value}: expected TOPIC=HZ") from None
    return rates


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["conformance", *argv])
    try:
        rates = parse_rates(arguments.rate)
    except ValueError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    rclpy.init(args=[])  # the arguments are ours (argparse): none is for rcl
    probe = Probe(arguments.namespace)
    executor = LeanExecutor()
    executor.add_node(probe)
    try:
        deadline = time.monotonic() + arguments.wait
        while not probe.declared and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            probe.poll()
        if not probe.declared:
            info = probe.observed.info is not None
            print(
                f"{PROG}: error: no simulator ready within {arguments.wait:g} s in ROS domain "
                f"{probe.get_namespace()} ({'simulator/info seen' if info else 'no simulator/info'})",
                file=sys.stderr,
            )
            return 2
        end = time.monotonic() + arguments.duration
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        for _ in range(20):  # the diagnostics after the bad command
            executor.spin_once(timeout_sec=0.05)
        items = judge(probe.finish(), arguments.stepping, rates, arguments.expect_restart)
    finally:
        executor.shutdown()
        probe.destroy_node()
        rclpy.try_shutdown()
    for item in items:
        print(item.line())
    failed = [i for i in items if i.passed is False]
    checked = [i for i in items if i.passed is not None]
    print(
        f"{len(checked) - len(failed)}/{len(checked)} items pass"
        + (f"; failed: {', '.join(i.name for i in failed)}" if failed else "")
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
