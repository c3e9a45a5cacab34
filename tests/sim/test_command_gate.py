"""iauv_sim.command_gate: which command answers which tick, late, foreign and duplicate commands, silent
actuators and their safe state, and the timing figures."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from iauv_sim.command_gate import ACTUATORS, ARM, GRIPPER, THRUSTERS, CommandGate, Refusal

TICK = 10_000_000
ONE = np.ones(3)


def gate(realtime: bool = False, wait: float = 2.0) -> CommandGate:
    return CommandGate(ACTUATORS, wait, wait, 30.0, 50 * TICK, TICK, 0.01, realtime=realtime)


def answer_all(g: CommandGate, tick: int, value: float = 1.0) -> None:
    for actuator in ACTUATORS:
        assert g.offer(actuator, tick, np.full(3, value)) is None


def test_a_tick_is_answered_by_the_first_command_stamped_with_it_on_every_actuator() -> None:
    g = gate()
    g.open(0)
    assert g.offer(ARM, 0, ONE) is None
    assert g.offer(ARM, 0, 2 * ONE) is Refusal.DUPLICATE
    assert g.offer(GRIPPER, 0, ONE) is None

    def later() -> None:
        time.sleep(0.05)
        g.offer(THRUSTERS, 0, ONE)

    threading.Thread(target=later).start()
    start = time.monotonic()
    assert g.wait() == []
    assert time.monotonic() - start < 1.0
    commands = g.close(0)
    assert commands[ARM].tolist() == [1.0, 1.0, 1.0]  # the duplicate did not replace it
    assert g.timing()["unanswered_ticks"] == 0


def test_late_and_foreign_commands_answer_nothing_and_never_replace_the_tick_s_command_in_lockstep() -> None:
    g = gate()
    g.open(0)
    answer_all(g, 0)
    g.close(0)
    g.open(TICK)
    assert g.offer(ARM, 0, 9 * ONE) is Refusal.LATE  # answers the previous tick
    assert g.offer(ARM, 5 * TICK, 9 * ONE) is Refusal.FOREIGN  # a tick that never was
    assert g.offer(ARM, 12345, 9 * ONE) is Refusal.FOREIGN  # not a tick's stamp
    answer_all(g, TICK, 2.0)
    assert g.wait() == []
    assert g.close(TICK)[ARM].tolist() == [2.0, 2.0, 2.0]
    refused = g.timing()["refused"]
    assert refused == {"arm late": 1, "arm foreign stamp": 2}


def test_unstamped_thrust_answers_until_a_stamped_thrust_command_is_seen() -> None:
    """Contract v1's unstamped thrusters/command still drives a v1 stack; once stamped thrust commands
    come, a stray unstamped publisher cannot take the vehicle over."""
    g = gate()
    g.open(0)
    assert g.offer(THRUSTERS, None, ONE) is None
    assert g.offer(THRUSTERS, None, 5 * ONE) is Refusal.DUPLICATE
    g.close(0)
    g.open(TICK)
    assert g.offer(THRUSTERS, TICK, 2 * ONE) is None
    assert g.offer(THRUSTERS, None, 1e9 * ONE) is Refusal.UNSTAMPED
    assert g.close(TICK)[THRUSTERS].tolist() == [2.0, 2.0, 2.0]


def step(g: CommandGate, k: int, answering: tuple[str, ...]) -> tuple[list[str], float, dict]:
    """Tick k answered by `answering`: the actuators it missed, the wall time it waited, its commands."""
    g.open(k * TICK)
    for actuator in answering:
        g.offer(actuator, k * TICK, ONE)
    start = time.monotonic()
    missing = g.wait()
    waited = time.monotonic() - start
    return missing, waited, g.close(k * TICK)


def test_a_silent_actuator_is_no_longer_waited_for_and_reaches_its_safe_state() -> None:
    """The wait is long (1 s) so that telling a wait from none does not depend on the machine's load:
    a test process left out by the scheduler for tens of milliseconds once failed a 50 ms version."""
    g = CommandGate(ACTUATORS, 1.0, 1.0, 30.0, 3 * TICK, TICK, 0.01, realtime=False)
    for k in range(6):
        missing, waited, commands = step(g, k, (ARM, GRIPPER, THRUSTERS) if k == 0 else (ARM, GRIPPER))
        if k == 1:
            assert missing == [THRUSTERS] and waited >= 0.95
        if k >= 2:
            assert missing == [] and waited < 0.5  # the silent thrusters are not waited for
        if k >= 3:
            assert commands[THRUSTERS] is None  # silent for the command timeout: the safe state
    assert g.in_safe_state(5 * TICK) == [THRUSTERS]
    g.open(6 * TICK)
    g.offer(THRUSTERS, 6 * TICK, ONE)  # it answers again
    assert g.timing()["silent"] == []


def test_a_first_answer_is_awaited_longer_than_any_later_one() -> None:
    """The stack's first pass through a tick does one-time work: tick 0 waits first_wait_timeout (here
    30 s) for each actuator's first answer (the gripper's comes after 0.15 s, past wait_timeout's
    0.05 s); later ticks wait wait_timeout."""
    g = CommandGate(ACTUATORS, 0.05, 30.0, 30.0, 50 * TICK, TICK, 0.01, realtime=False)
    g.open(0)
    g.offer(THRUSTERS, 0, ONE)
    g.offer(ARM, 0, ONE)
    threading.Timer(0.15, g.offer, (GRIPPER, 0, ONE)).start()
    assert g.wait() == []
    g.close(0)
    missing, waited, _ = step(g, 1, (THRUSTERS, ARM))
    assert missing == [GRIPPER] and waited < 15.0  # wait_timeout: it has answered once
    assert g.timing()["unanswered_ticks"] == 1


def test_an_actuator_that_never_answers_is_silenced_after_the_first_wait_and_not_awaited_long_again() -> None:
    g = CommandGate(ACTUATORS, 0.05, 1.0, 30.0, 50 * TICK, TICK, 0.01, realtime=False)
    missing, waited, _ = step(g, 0, (THRUSTERS, ARM))
    assert missing == [GRIPPER] and waited >= 0.95
    for k in (1, 2):
        missing, waited, _ = step(g, k, (THRUSTERS, ARM))
        assert missing == [] and waited < 0.9  # silent: not awaited
    g.open(3 * TICK)
    assert g.offer(GRIPPER, 2 * TICK, ONE) is Refusal.LATE  # it speaks (late): awaited again, but briefly
    g.close(3 * TICK)
    missing, waited, _ = step(g, 4, (THRUSTERS, ARM))
    assert missing == [GRIPPER] and 0.04 <= waited < 0.9


def test_a_live_actuator_is_awaited_past_the_wait_timeout_and_one_that_dies_no_longer() -> None:
    """A controller whose writer is alive by liveliness is slow, not dead: its answer after 0.3 s (six
    wait_timeouts) still answers its tick, so a stalled stack leaves no tick unanswered. Once its writer
    loses its liveliness (a process that died) the wait under way ends at once."""
    g = CommandGate(ACTUATORS, 0.05, 0.05, 30.0, 50 * TICK, TICK, 0.01, realtime=False)
    assert step(g, 0, ACTUATORS)[0] == []
    g.set_live(THRUSTERS, "thrusters/command_stamped", True)
    g.open(TICK)
    g.offer(ARM, TICK, ONE)
    g.offer(GRIPPER, TICK, ONE)
    threading.Timer(0.3, g.offer, (THRUSTERS, TICK, ONE)).start()
    assert g.wait() == []
    g.close(TICK)
    threading.Timer(0.3, g.set_live, (THRUSTERS, "thrusters/command_stamped", False)).start()
    missing, waited, _ = step(g, 2, (ARM, GRIPPER))
    assert missing == [THRUSTERS] and 0.25 <= waited < 15.0
    assert g.timing()["unanswered_ticks"] == 1  # tick 2 only


def test_when_every_actuator_is_silent_a_tick_waits_for_any_of_them() -> None:
    g = CommandGate(ACTUATORS, 0.05, 0.05, 30.0, 3 * TICK, TICK, 0.01, realtime=False)
    g.open(0)
    assert g.wait() == list(ACTUATORS)
    g.close(0)
    g.open(TICK)
    start = time.monotonic()
    g.wait()
    assert time.monotonic() - start >= 0.04


def test_in_realtime_a_late_command_is_taken_when_it_is_the_newest() -> None:
    g = gate(realtime=True)
    g.open(0)
    answer_all(g, 0)
    g.close(0)
    g.open(TICK)
    g.close(TICK)  # stepped before its commands came
    g.open(2 * TICK)
    assert g.offer(ARM, TICK, 3 * ONE) is Refusal.LATE
    assert g.offer(ARM, 0, 4 * ONE) is Refusal.LATE  # older than the one taken: not taken
    assert g.close(2 * TICK)[ARM].tolist() == [3.0, 3.0, 3.0]
    timing = g.timing()
    assert timing["unanswered_ticks"] == 2
    # at 20 ms the arm's command was one tick old, the others' (from tick 0) two
    assert timing["age"]["max"] == pytest.approx(0.02)


def test_the_timing_figures_measure_latency_after_the_tick_s_joint_states() -> None:
    g = gate()
    g.open(0, wall=100.0)
    for actuator in ACTUATORS:
        g.offer(actuator, 0, ONE, wall=100.004)
    g.close(0)
    g.open(TICK, wall=100.02)
    for actuator in ACTUATORS:
        g.offer(actuator, TICK, ONE, wall=100.035)
    g.close(TICK)
    timing = g.timing()
    assert timing["latency"]["max"] == pytest.approx(0.015)
    assert timing["ticks_answered_in_time"] == 1  # 15 ms is more than the 10 ms period
    assert timing["jitter"]["max"] == pytest.approx(0.01)


def test_a_command_after_the_step_within_a_period_of_its_joint_states_counts_within_a_period() -> None:
    """Realtime: the step comes before the period since joint_states is over (the simulator's own
    physics and publishing came first). A late command within the period counts within a period, not
    as answered before the step, and its latency is measured; one after the period counts in neither."""
    g = gate(realtime=True)
    g.open(0, wall=100.0)
    for actuator in ACTUATORS:
        g.offer(actuator, 0, ONE, wall=100.003)
    g.close(0)  # answered before the step, 3 ms after joint_states
    g.open(TICK, wall=100.012)
    for actuator in (THRUSTERS, GRIPPER):
        g.offer(actuator, TICK, ONE, wall=100.015)
    g.close(TICK)  # at 100.020: the arm's answer is not in yet
    assert g.offer(ARM, TICK, ONE, wall=100.021) is Refusal.LATE  # 9 ms after its joint_states
    assert g.offer(ARM, TICK, 2 * ONE, wall=100.021) is Refusal.LATE  # a second one: not its first
    g.open(2 * TICK, wall=100.022)
    for actuator in (THRUSTERS, GRIPPER):
        g.offer(actuator, 2 * TICK, ONE, wall=100.025)
    g.close(2 * TICK)
    g.offer(ARM, 2 * TICK, ONE, wall=100.033)  # 11 ms: more than a period
    g.open(3 * TICK, wall=100.034)
    for actuator in ACTUATORS:
        g.offer(actuator, 3 * TICK, ONE, wall=100.036)
    g.close(3 * TICK)  # judges tick 2
    timing = g.timing()
    assert (timing["unanswered_ticks"], timing["ticks_answered_in_time"]) == (2, 2)  # ticks 0 and 3
    assert timing["ticks_answered_within_a_period"] == 2  # ticks 0 and 1; 2 is out, 3 not judged yet
    assert timing["latency_by_actuator"][ARM]["max"] == pytest.approx(0.011)
