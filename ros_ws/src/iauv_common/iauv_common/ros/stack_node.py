"""The base of every node of the stack: its part in the start-up handshake, the simulator it talks
to, and what happens when that simulator restarts (docs/interfaces.md, "Start-up", "Restarts").

Each node publishes its iauv_msgs/Readiness on stack/node_ready (latched): not ready, with what it
waits for, and ready once it has everything it needs to answer (the robot's description, the grasp
plan, and the simulator's info when a simulator publishes one). A simulator that publishes no
simulator/info speaks contract version 1: the node works with it as such, and says so once. A
simulator's time that goes back (a new simulator, a reset), or a new session on simulator/info, is a
restart: the node forgets every stamped input and its own state
(`on_restart`), logs it, and follows the new time.
"""

from __future__ import annotations

from typing import Literal

from rclpy.clock import Clock, ClockType

from iauv_common import contract
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import LATCHED
from iauv_common.ros.readiness import published_topics, readiness_of
from iauv_common.validation import Schema, field
from iauv_msgs.msg import Readiness, SimulatorInfo


class StackNodeConfig(Schema):
    stepping: Literal["auto", "lockstep", "realtime"] = field("how ticks are answered; auto: as simulator/info says")
    answer_deadline: float = field(
        "realtime: answer with the newest inputs this long after a tick's joint_states", "s", gt=0.0, le=1.0
    )
    wait_for_sensors: bool = field("wait for the tick's sample of each sensor used at the tick rate")
    sensor_patience: float = field(
        "lockstep: answer without a tick's sensor sample this long after its joint_states", "s (wall)", gt=0.0
    )
    frame_patience: float = field(
        "lockstep: take an announced camera frame without a perception result this long after the joint_states "
        "of the tick that waits for it as lost",
        "s (wall)",
        gt=0.0,
    )


class StackNode(LeanNode):
    def __init__(self, name: str, **node_options: object) -> None:
        super().__init__(name, **node_options)
        self.stack_config = node_config(self, StackNodeConfig, package_defaults("iauv_common", "stack_node"))
        self.simulator: SimulatorInfo | None = None
        self.restarts = 0
        self._readiness: tuple[bool, str, tuple[str, ...]] | None = None
        self._readiness_pub = self.create_publisher(Readiness, contract.NODE_READY, LATCHED)
        self.create_subscription(SimulatorInfo, contract.SIMULATOR_INFO, self._on_simulator_info, LATCHED)
        # until ready: matching takes a moment after discovery, and no message says when it is done
        self._readiness_poll = self.create_timer(
            0.05, self.update_readiness, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )

    # -- readiness -------------------------------------------------------------------------------
    def waiting_for(self) -> list[str]:
        """What the node still needs before it can answer (extended by subclasses). simulator/info only
        while some simulator publishes it (contract v2): a v1 simulator publishes none. Then a matched
        publisher on each of its subscriptions to a topic the simulator says it publishes: a sensor is
        best effort, and a sample published before the match is lost (the first camera_info once was,
        and the pose estimator waited for it while the lockstep waited for the pose estimator)."""
        if self.simulator is None and self.count_publishers(self.resolve_topic_name(contract.SIMULATOR_INFO)):
            return [contract.SIMULATOR_INFO]
        if self.simulator is None:
            return []
        offered = set(self.simulator.published_topics)
        unmatched = {
            s.topic_name for s in self.subscriptions if s.topic_name in offered and not s.get_publisher_count()
        }
        return [f"a matched publisher of {topic}" for topic in sorted(unmatched)]

    @property
    def contract_version(self) -> int:
        """The simulator's contract version: 1 when it publishes no simulator/info."""
        return self.simulator.contract_version if self.simulator is not None else 1

    def update_readiness(self) -> None:
        """Publish the node's readiness (with the topics it publishes) when it changed."""
        missing = self.waiting_for()
        state = (not missing, ", ".join(missing), tuple(published_topics(self)))
        if state == self._readiness:
            return
        self._readiness = state
        self._readiness_pub.publish(readiness_of(self, state[0], state[1]))
        if state[0]:
            self.get_logger().info("ready")
            self._readiness_poll.cancel()
        else:
            self._readiness_poll.reset()

    # -- the simulator ---------------------------------------------------------------------------
    @property
    def stepping(self) -> str:
        """lockstep or realtime: the node's parameter, else the simulator's (lockstep when it says nothing)."""
        if self.stack_config.stepping != "auto":
            return self.stack_config.stepping
        return self.simulator.stepping if self.simulator is not None else "lockstep"

    def _on_simulator_info(self, info: SimulatorInfo) -> None:
        previous, self.simulator = self.simulator, info
        if previous is None:
            self.get_logger().info(
                f"simulator {info.name or '(unnamed)'}: contract v{info.contract_version}, {info.stepping} stepping"
            )
            if info.contract_version > contract.CONTRACT_VERSION:
                self.get_logger().warning(
                    f"the simulator speaks contract v{info.contract_version}; this node knows up to "
                    f"v{contract.CONTRACT_VERSION}"
                )
        elif info.session != previous.session:
            self.restart(f"the simulator started a new session ({info.session})")
        self.update_readiness()

    def restart(self, reason: str, keep_through: int | None = None) -> None:
        """Forget the old simulator's time and everything stamped with it: every input when the new
        session announced itself (simulator/info), else (time went back to `keep_through` [ns]) the inputs
        stamped after it, which only the old session can have sent."""
        self.restarts += 1
        self.get_logger().warning(f"{reason}: restart {self.restarts}, the old session's inputs and the state reset")
        self.on_restart(keep_through)

    def on_restart(self, keep_through: int | None) -> None:
        """The node's own reset on a restart (subclasses): forget inputs stamped after `keep_through`
        [ns], or every input when it is None."""
