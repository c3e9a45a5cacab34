"""Our simulator as a third party's contract-v1 simulator is (`../shared/interfaces.md`):
`python -m tests.support.v1_simulator [--ros-args ...]`. It publishes none of what version 2 added
(simulator/info, diagnostics, /tf, /tf_static, the scene's markers), knows no thrusters/command_stamped and
no start-up handshake: it starts once a publisher exists on every command
topic and startup_settle has passed (run it with `-p startup:=peers`). The stack must take it for
version 1, say so, and still work with it (docs/interfaces.md, "Versions")."""

from __future__ import annotations

import sys
from typing import Any

from iauv_common import contract

import iauv_sim.simulator_node as simulator_node


class Unpublished:
    """Where the v2 simulator has a publisher that a v1 simulator lacks: nothing reaches the graph."""

    def publish(self, message: object) -> None:
        pass


V2_TOPICS = (contract.SIMULATOR_INFO, contract.DIAGNOSTICS, contract.TF, contract.TF_STATIC, contract.SCENE_MARKERS)


class V1Simulator(simulator_node.Simulator):
    def create_publisher(self, message_type: Any, topic: str, *args: Any, **kwargs: Any) -> Any:
        if topic in V2_TOPICS:
            return Unpublished()
        return super().create_publisher(message_type, topic, *args, **kwargs)

    def create_subscription(self, message_type: Any, topic: str, *args: Any, **kwargs: Any) -> Any:
        if topic in (contract.THRUST_COMMAND_STAMPED, contract.STACK_READY):
            return None
        return super().create_subscription(message_type, topic, *args, **kwargs)


if __name__ == "__main__":
    simulator_node.main(sys.argv[1:], V1Simulator)
