"""The orchestrator's node: its eye on the graph (the phases, the simulator's diagnostics, the stack's
readiness) and its voice (the safe abort).

It takes part in the start-up handshake (docs/interfaces.md, "Start-up") as a participant of the
sequencer: ready once the sequencer's mission/phase publisher has matched its subscription. The
topic is volatile, so a monitor matched after NAVIGATION was published would never see the mission's
first phases, and mission.json would lack them (it once began at POSITIONING, and a restart went
unnoticed).

The sequencer publishes the phase at every tick; the monitor takes what has come every
PHASE_POLL_PERIOD instead of being woken for each message (its reader is on a node of its own that
no executor waits on, and keeps PHASE_DEPTH messages, 5 s of ticks at 2x real time): the
orchestrator's CPU per tick fell from 0.97-1.09 to 0.80-0.85 ms (`scripts/iauv bench mission`'s
figure, start-up included, three alternated pairs on a slow 2-core host). What it does with a phase
(the history, the end of the mission, the progress line) needs it within 50 ms, not 10. The wall
time of a phase message is when it was received (its message info), not when it was taken.
"""

from __future__ import annotations

import threading
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from iauv_common import contract
from iauv_common.contract import NAMESPACE, Phase
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import LATCHED, RELIABLE
from iauv_common.ros.readiness import readiness_of
from rclpy.clock import Clock, ClockType
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from iauv_msgs.msg import MissionPhase, Readiness

MONITOR_NAME = "mission_monitor"
MONITOR = f"{NAMESPACE}/{MONITOR_NAME}"  # its fully qualified name, among the sequencer's participants
# A phase message this much older than the latest one [s] starts a new session (the simulator restarted).
RESTART_STEP_BACK = 0.5
PHASE_POLL_PERIOD = 0.05  # [s, steady] how often the phase messages that have come are taken
PHASE_DEPTH = 1000  # phase messages the reader keeps between two takes (module docstring)


class MissionMonitor(LeanNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__(MONITOR_NAME, namespace=NAMESPACE, **node_options)
        self.lock = threading.Lock()
        self.phase: MissionPhase | None = None
        self.history: list[dict[str, Any]] = []
        self.diagnostics: dict[str, str] = {}
        self.diagnostics_count = 0
        self.final_diagnostics = False  # the simulator's last diagnostics, as it stopped, are in
        self.stack_ready: Readiness | None = None
        self.restarts = 0
        # (wall [s, system clock, as received], sim [s]) at the first and the latest phase message of the session
        self.session_start: tuple[float, float] | None = None
        self.latest: tuple[float, float] | None = None
        self.abort_pub = self.create_publisher(String, contract.MISSION_ABORT, RELIABLE)
        self.readiness_pub = self.create_publisher(Readiness, contract.NODE_READY, LATCHED)
        self.phase_reader = LeanNode(f"{MONITOR_NAME}_phases", namespace=NAMESPACE, context=self.context)
        self.phase_sub = self.phase_reader.create_subscription(
            MissionPhase,
            contract.MISSION_PHASE,
            lambda _message: None,  # never called: take_phases takes the messages
            QoSProfile(depth=PHASE_DEPTH, reliability=ReliabilityPolicy.RELIABLE),
        )
        self.create_timer(PHASE_POLL_PERIOD, self.take_phases, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.create_subscription(DiagnosticArray, contract.DIAGNOSTICS, self.on_diagnostics, RELIABLE)
        self.create_subscription(Readiness, contract.STACK_READY, self.on_stack_ready, LATCHED)
        self.announced: bool | None = None
        # Steady clock: matching takes a moment after discovery, and no message says when it is done.
        self.readiness_poll = self.create_timer(
            0.05, self.announce_readiness, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self.announce_readiness()

    def announce_readiness(self) -> None:
        """Not ready until a publisher of mission/phase has matched the monitor's subscription, then ready
        (published when it changes; the poll stops once ready)."""
        ready = self.phase_sub.get_publisher_count() > 0
        if ready != self.announced:
            self.announced = ready
            detail = "" if ready else f"a matched publisher of {self.phase_sub.topic_name}"
            self.readiness_pub.publish(readiness_of(self, ready, detail))
        if ready:
            self.readiness_poll.cancel()

    def destroy_node(self) -> None:
        self.phase_reader.destroy_node()
        super().destroy_node()

    def take_phases(self) -> None:
        """Every phase message come since the last take, in order."""
        handle = self.phase_sub.handle
        with handle:
            while (taken := handle.take_message(MissionPhase, False)) is not None:
                self.on_phase(taken[0], taken[1]["received_timestamp"] * 1e-9)

    def on_phase(self, message: MissionPhase, received: float) -> None:
        """One phase message, received at `received` [s, system clock]."""
        with self.lock:
            stamp = message.header.stamp.sec + message.header.stamp.nanosec * 1e-9
            if self.phase is not None and stamp + RESTART_STEP_BACK < self.sim_time:
                self.restarts += 1
                self.history.append({"time": stamp, "phase": "RESTART", "reason": "the simulator restarted"})
                self.session_start = None
            self.latest = (received, stamp)
            if self.session_start is None:
                self.session_start = self.latest
            changed = self.phase is None or (message.phase, message.transitions) != (
                self.phase.phase,
                self.phase.transitions,
            )
            if changed and message.phase != Phase.IDLE:
                start = message.phase_start.sec + message.phase_start.nanosec * 1e-9
                self.history.append({"time": start, "phase": message.name, "reason": message.reason})
            self.phase = message

    def on_diagnostics(self, message: DiagnosticArray) -> None:
        for status in message.status:
            if status.hardware_id == "iauv_sim" or status.name.startswith("iauv_sim"):
                with self.lock:
                    self.diagnostics = {kv.key: kv.value for kv in status.values}
                    self.diagnostics_count += 1
                    self.final_diagnostics |= self.diagnostics.get(contract.FINAL_DIAGNOSTICS_KEY) == "true"

    def on_stack_ready(self, message: Readiness) -> None:
        self.stack_ready = message

    @property
    def sim_time(self) -> float:
        if self.phase is None:
            return 0.0
        return self.phase.header.stamp.sec + self.phase.header.stamp.nanosec * 1e-9

    def real_time_factor_over_run(self) -> float:
        """Sim seconds per wall second from the session's first phase message to its latest (the
        simulator's `real_time_factor` is the last diagnostics window's); nan before two of them."""
        with self.lock:
            if self.session_start is None or self.latest is None or self.latest[0] <= self.session_start[0]:
                return float("nan")
            return (self.latest[1] - self.session_start[1]) / (self.latest[0] - self.session_start[0])

    def abort(self, reason: str) -> None:
        self.abort_pub.publish(String(data=reason))
