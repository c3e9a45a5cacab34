"""The smallest lockstep client of the contract: answers every tick with fixed commands, or with a PD
holding the joints where the first tick found them (a command that depends on the state).

It speaks contract v1 by default (unstamped thrusters/command, stamped JointState efforts: what a
three-line stub of a third party does) and v2 with `stamped` (thrusters/command_stamped); with
`liveliness` its publishers offer the stack's liveliness lease (iauv_common.ros.qos.COMMAND). Run it as a
script (`python -m tests.support.stub_controller [--arm-effort E] [--stamped]`) or use StubController
in process. `before_answer` (a callable) runs before each tick's answer: tests use it to send bad
commands first. As a script, SIGUSR1 prints every thread's Python stack on stderr (a stop that hangs).
"""

from __future__ import annotations

import argparse
import faulthandler
import signal
import sys
import time
from collections.abc import Callable

import rclpy
from iauv_common import contract
from iauv_common.contract import ARM_JOINTS, FINGER_JOINTS
from iauv_common.ros.qos import COMMAND, RELIABLE
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from iauv_msgs.msg import ThrusterCommand

ARM, FINGERS = list(ARM_JOINTS), list(FINGER_JOINTS)


class StubController(Node):
    def __init__(
        self,
        thrust: list[float] | None = None,
        arm_effort: float = 0.0,
        gripper_effort: float = 0.0,
        hold_gain: float = 0.0,
        stamped: bool = False,
        liveliness: bool = False,
        **node_options: object,
    ) -> None:
        super().__init__("stub_controller", **node_options)
        self.hold_gain = hold_gain
        self.hold: dict[str, float] | None = None
        self.thrust = list(thrust or [0.0] * 6)
        self.arm_effort, self.gripper_effort = arm_effort, gripper_effort
        self.stamped = stamped
        self.before_answer: Callable[[], object] | None = None
        qos = COMMAND if liveliness else RELIABLE
        if stamped:
            self.thrust_pub = self.create_publisher(ThrusterCommand, contract.THRUST_COMMAND_STAMPED, qos)
        else:
            self.thrust_pub = self.create_publisher(Float64MultiArray, contract.THRUST_COMMAND, qos)
        self.arm_pub = self.create_publisher(JointState, contract.ARM_COMMAND, qos)
        self.gripper_pub = self.create_publisher(JointState, contract.GRIPPER_COMMAND, qos)
        self.create_subscription(JointState, contract.JOINT_STATES, self.on_tick, RELIABLE)
        self.ticks = 0

    def effort(self, state: JointState, joints: list[str], constant: float) -> list[float]:
        position = dict(zip(state.name, state.position, strict=True))
        velocity = dict(zip(state.name, state.velocity, strict=True))
        if self.hold is None:
            self.hold = dict(position)
        return [
            constant - self.hold_gain * (position[j] - self.hold[j]) - 0.2 * self.hold_gain * velocity[j]
            for j in joints
        ]

    def on_tick(self, state: JointState) -> None:
        if self.before_answer is not None:
            self.before_answer()
        if self.stamped:
            self.thrust_pub.publish(ThrusterCommand(header=state.header, thrust=self.thrust))
        else:
            self.thrust_pub.publish(Float64MultiArray(data=self.thrust))
        self.arm_pub.publish(JointState(header=state.header, name=ARM, effort=self.effort(state, ARM, self.arm_effort)))
        self.gripper_pub.publish(
            JointState(header=state.header, name=FINGERS, effort=self.effort(state, FINGERS, self.gripper_effort))
        )
        self.ticks += 1


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--arm-effort", type=float, default=0.0)
    parser.add_argument("--stamped", action="store_true", help="contract v2: stamped thrust")
    parser.add_argument("--liveliness", action="store_true", help="publishers offer the stack's liveliness lease")
    parser.add_argument("--stall-at", type=int, help="before answering this tick (counted from 0) ...")
    parser.add_argument("--stall-for", type=float, default=0.0, help="... sleep this long [s, wall]")
    arguments, ros_args = parser.parse_known_args(argv)
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    rclpy.init(args=ros_args)
    node = StubController(arm_effort=arguments.arm_effort, stamped=arguments.stamped, liveliness=arguments.liveliness)
    if arguments.stall_at is not None:
        node.before_answer = lambda: time.sleep(arguments.stall_for) if node.ticks == arguments.stall_at else None
    try:
        # Back in Python every 0.1 s: twice in fresh-clone suites SIGINT left rclpy.spin blocked in its
        # wait for good (rclpy's own handling of the signal never woke it, and no message came to wake it).
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main(sys.argv[1:])
