"""Our simulator with one deliberate breach of the contract, for the conformance kit's tests:
`python -m tests.support.broken_simulator VARIANT [--ros-args ...]`.

- wrong_frame: the IMU's frame_id is "imu" instead of imu_link;
- missing_tick: tick 20 publishes everything but its joint_states;
- nan_accepted: thrust commands are not checked (a non-finite one reaches the physics);
- (a wrong rate needs no code: the simulator's sensors.imu.rate parameter).
"""

from __future__ import annotations

import sys

import numpy as np
from iauv_common.contract import IMU_FRAME

import iauv_sim.simulator_node as simulator_node
from iauv_sim.commands import Verdict


class Relabelled:
    """A publisher that changes the frame_id of what it publishes."""

    def __init__(self, publisher: object, frame: str) -> None:
        self.publisher, self.frame = publisher, frame

    def publish(self, message: object) -> None:
        message.header.frame_id = self.frame
        self.publisher.publish(message)

    def __getattr__(self, name: str) -> object:
        return getattr(self.publisher, name)


class SkipsATick:
    """A joint_states publisher that leaves out one tick."""

    def __init__(self, publisher: object, skipped: int) -> None:
        self.publisher, self.skipped, self.count = publisher, skipped, 0

    def publish(self, message: object) -> None:
        self.count += 1
        if self.count != self.skipped + 1:
            self.publisher.publish(message)

    def __getattr__(self, name: str) -> object:
        return getattr(self.publisher, name)


def broken(variant: str) -> simulator_node.Simulator:
    node = simulator_node.Simulator()
    if variant == "wrong_frame":
        assert IMU_FRAME != "imu"
        node.imu_pub = Relabelled(node.imu_pub, "imu")
    elif variant == "missing_tick":
        node.joint_pub = SkipsATick(node.joint_pub, 20)
    return node


def main(argv: list[str]) -> None:
    variant, args = argv[0], argv[1:]
    if variant == "nan_accepted":
        simulator_node.validate_thrust = lambda data, count: Verdict(np.asarray(data, dtype=float), None)
    simulator_node.main(args, lambda: broken(variant))


if __name__ == "__main__":
    main(sys.argv[1:])
