"""iauv_tools.launch.monitor: the orchestrator's monitor takes part in the start-up handshake, keeps
the mission's phases (taken as they have come, not waited on one by one), a restart among them, and
the simulator's diagnostics, its last ones noted."""

from __future__ import annotations

import time

import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from iauv_common import contract
from iauv_common.contract import Phase
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.qos import LATCHED_PER_PUBLISHER, RELIABLE
from rclpy.node import Node

from iauv_msgs.msg import MissionPhase, Readiness
from iauv_tools.launch.monitor import MONITOR, PHASE_DEPTH, MissionMonitor
from tests.support.ros_harness import Recorder, harness, wait_for

pytestmark = pytest.mark.process


def phase(stamp: float, which: Phase, start: float, transitions: int) -> MissionPhase:
    message = MissionPhase(phase=int(which), name=which.name, reason=f"{which.name} reason", transitions=transitions)
    message.header.stamp.sec, message.header.stamp.nanosec = divmod(round(stamp * 1e9), 1_000_000_000)
    message.phase_start.sec, message.phase_start.nanosec = divmod(round(start * 1e9), 1_000_000_000)
    return message


def test_the_monitor_is_ready_once_a_phase_publisher_has_matched_it_and_keeps_each_phase_and_restart() -> None:
    with harness() as h:
        readiness = h.add(Recorder(h.context, {contract.NODE_READY: (Readiness, LATCHED_PER_PUBLISHER)}))
        monitor = h.add(MissionMonitor(context=h.context))
        assert wait_for(lambda: readiness.get(contract.NODE_READY))
        first = readiness.get(contract.NODE_READY)[0]
        assert first.node == MONITOR and not first.ready and contract.MISSION_PHASE in first.detail, first
        assert f"/iauv/{contract.MISSION_ABORT}" in first.published_topics
        sequencer = h.add(Node("sequencer", namespace="iauv", context=h.context))
        publisher = sequencer.create_publisher(MissionPhase, contract.MISSION_PHASE, RELIABLE)
        assert wait_for(lambda: readiness.get(contract.NODE_READY)[-1].ready), readiness.get(contract.NODE_READY)
        session = [
            phase(0.0, Phase.IDLE, 0.0, 0),
            phase(0.01, Phase.NAVIGATION, 0.01, 1),
            phase(0.02, Phase.NAVIGATION, 0.01, 1),
            phase(5.0, Phase.TRACKING, 5.0, 2),
        ]
        again = [phase(0.0, Phase.NAVIGATION, 0.0, 1), phase(3.0, Phase.TRACKING, 3.0, 2)]
        for message in (*session, *again):
            publisher.publish(message)
        assert wait_for(lambda: monitor.sim_time == 3.0)
    assert [(t["phase"], t["time"]) for t in monitor.history] == [
        ("NAVIGATION", 0.01),
        ("TRACKING", 5.0),
        ("RESTART", 0.0),
        ("NAVIGATION", 0.0),
        ("TRACKING", 3.0),
    ]
    assert monitor.restarts == 1 and monitor.history[1]["reason"] == "TRACKING reason"


def test_the_monitor_takes_the_phases_that_have_come_in_order_without_waiting_on_each() -> None:
    """The sequencer publishes the phase at every tick: the monitor's executor waits on no phase reader,
    and a poll takes a burst of them in order, each with the wall time it was received at."""
    with harness() as h:
        monitor = h.add(MissionMonitor(context=h.context))
        assert f"{contract.NAMESPACE}/{contract.MISSION_PHASE}" not in {s.topic_name for s in monitor.subscriptions}
        assert f"{contract.NAMESPACE}/{contract.DIAGNOSTICS}" in {s.topic_name for s in monitor.subscriptions}
        # a LeanNode's reliable writer keeps RELIABLE_PUBLISHER_DEPTH samples: on a loaded machine a
        # burst overflows the shared-memory port, and what was dropped there is sent again from it
        sequencer = h.add(LeanNode("sequencer", namespace="iauv", context=h.context))
        publisher = sequencer.create_publisher(MissionPhase, contract.MISSION_PHASE, RELIABLE)
        assert wait_for(lambda: publisher.get_subscription_count() > 0)
        before = time.time()
        burst = [phase(0.01 * k, Phase.NAVIGATION, 0.01, 1) for k in range(1, PHASE_DEPTH // 2)]
        burst += [phase(0.01 * k, Phase.TRACKING, 5.0, 2) for k in range(PHASE_DEPTH // 2, PHASE_DEPTH)]
        for message in burst:
            publisher.publish(message)
        assert wait_for(lambda: monitor.sim_time == pytest.approx(0.01 * (PHASE_DEPTH - 1)))
        assert [t["phase"] for t in monitor.history] == ["NAVIGATION", "TRACKING"] and monitor.restarts == 0
        assert before <= monitor.session_start[0] <= monitor.latest[0] <= time.time()
        assert monitor.session_start[1] == pytest.approx(0.01)


def diagnostics(ticks: int, final: bool) -> DiagnosticArray:
    status = DiagnosticStatus(name="iauv_sim: simulator", hardware_id="iauv_sim")
    status.values = [KeyValue(key="ticks", value=str(ticks))]
    if final:
        status.values.append(KeyValue(key=contract.FINAL_DIAGNOSTICS_KEY, value="true"))
    return DiagnosticArray(status=[status])


def test_the_monitor_keeps_the_latest_diagnostics_and_notes_the_simulators_last() -> None:
    with harness() as h:
        monitor = h.add(MissionMonitor(context=h.context))
        simulator = h.add(Node("simulator", namespace="iauv", context=h.context))
        publisher = simulator.create_publisher(DiagnosticArray, contract.DIAGNOSTICS, RELIABLE)
        assert wait_for(lambda: publisher.get_subscription_count() > 0)
        publisher.publish(diagnostics(100, final=False))
        assert wait_for(lambda: monitor.diagnostics_count == 1)
        assert monitor.diagnostics == {"ticks": "100"} and not monitor.final_diagnostics
        publisher.publish(diagnostics(142, final=True))
        assert wait_for(lambda: monitor.final_diagnostics)
        assert monitor.diagnostics_count == 2 and monitor.diagnostics["ticks"] == "142"
