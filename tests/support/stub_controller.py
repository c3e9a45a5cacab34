"""The smallest lockstep client of the contract: answers every tick with fixed commands, or with a PD
holding the joints where the first tick found them (a command that depends on the state).

Run as a script (`python -m tests.support.stub_controller [--arm-effort E]`) or use StubController in
process. It subscribes to joint_states and publishes the three commands with the tick's stamp.
"""

from __future__ import annotations

import argparse
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

ARM = [f"arm_joint_{k}" for k in range(1, 8)]
FINGERS = [f"finger_{f}_joint_{k}" for f in (1, 2, 3) for k in (1, 2)]
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)


class StubController(Node):
    def __init__(
        self,
        thrust: list[float] | None = None,
        arm_effort: float = 0.0,
        gripper_effort: float = 0.0,
        hold_gain: float = 0.0,
        **node_options: object,
    ) -> None:
        super().__init__("stub_controller", **node_options)
        self.hold_gain = hold_gain
        self.hold: dict[str, float] | None = None
        self.thrust = Float64MultiArray(data=thrust or [0.0] * 6)
        self.arm_effort, self.gripper_effort = arm_effort, gripper_effort
        self.thrust_pub = self.create_publisher(Float64MultiArray, "thrusters/command", RELIABLE)
        self.arm_pub = self.create_publisher(JointState, "arm/command", RELIABLE)
        self.gripper_pub = self.create_publisher(JointState, "gripper/command", RELIABLE)
        self.create_subscription(JointState, "joint_states", self.on_tick, RELIABLE)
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
        self.thrust_pub.publish(self.thrust)
        self.arm_pub.publish(JointState(header=state.header, name=ARM, effort=self.effort(state, ARM, self.arm_effort)))
        self.gripper_pub.publish(
            JointState(header=state.header, name=FINGERS, effort=self.effort(state, FINGERS, self.gripper_effort))
        )
        self.ticks += 1


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--arm-effort", type=float, default=0.0)
    arguments, ros_args = parser.parse_known_args(argv)
    rclpy.init(args=ros_args)
    node = StubController(arm_effort=arguments.arm_effort)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main(sys.argv[1:])
