"""Which command answers which tick, and when a tick may be stepped (docs/interfaces.md, "Stepping").
Pure, thread-safe: the executor thread offers commands, the stepping loop opens, waits and applies.

Actuators: the thrusters (thrusters/command_stamped of contract v2, or the unstamped v1
thrusters/command), the arm and the gripper (arm/command, gripper/command: JointState with the tick's
stamp). A command answers tick t when it carries t's stamp and is the first valid one for that
actuator at t; a command stamped before the open tick is late, one stamped after it (or never
opened) is foreign, a second one for the same tick is a duplicate: none of these answers a tick, all
are counted. An unstamped thrust command answers the open tick only while no stamped thrust command
has been seen (a v1 stack); afterwards it is ignored and counted, so that a stray unstamped publisher
can never take the vehicle over. In realtime a late command is still applied when it is the newest
one (a late command beats a stale one), counted as late.

Lockstep waits, per tick, for every actuator of `lockstep` that is not silent; an actuator that
leaves a tick unanswered for `wait_timeout` wall seconds becomes silent (later ticks stop waiting for
it until it answers again). Its first answer is awaited for `first_wait_timeout` instead: the stack's
first pass through a tick does one-time work (first messages through every node, first calls into
its libraries) that takes far longer than any later tick on a loaded machine. An actuator whose
publisher is alive by DDS liveliness (`set_live`: a writer that offers a lease and still asserts it) is
awaited `live_wait_timeout`: it is slow (a loaded machine stalled the stack for 1 s, and the tick
stepped unanswered made the run differ from the same run on an idle machine), not dead; a dead one
loses its liveliness within about a lease and is awaited `wait_timeout` from then. Both modes: an
actuator with no valid command for `command_timeout` of sim time is in its safe state (the caller
applies it: zero thrust, joints holding).
"""

from __future__ import annotations

import enum
import threading
import time
from collections import Counter, deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
THRUSTERS, ARM, GRIPPER = "thrusters", "arm", "gripper"
ACTUATORS = (THRUSTERS, ARM, GRIPPER)


class Refusal(enum.Enum):
    LATE = "late"
    FOREIGN = "foreign stamp"
    DUPLICATE = "duplicate for its tick"
    UNSTAMPED = "unstamped while stamped thrust commands drive the thrusters"


@dataclass
class _Actuator:
    values: Array | None = None  # the command applied from now on
    stamp: int | None = None  # the tick it answered (None: unstamped)
    answered: int | None = None  # the open tick it answered
    last_valid_tick: int | None = None  # sim time [ns] of the newest tick a valid command came for
    silent: bool = False
    started: bool = False  # it answered a tick, or was silenced once: later waits are wait_timeout
    live_topics: frozenset[str] = frozenset()  # its command topics with a writer alive by liveliness


def percentiles(samples: Iterable[float]) -> dict[str, float]:
    """p50, p99 and max of samples (nan when there are none)."""
    values = np.asarray(list(samples), dtype=float)
    if not values.size:
        return {"p50": float("nan"), "p99": float("nan"), "max": float("nan")}
    p50, p99 = np.percentile(values, [50, 99])
    return {"p50": float(p50), "p99": float(p99), "max": float(values.max())}


class CommandGate:
    def __init__(
        self,
        lockstep: Iterable[str],
        wait_timeout: float,
        first_wait_timeout: float,
        live_wait_timeout: float,
        command_timeout_ns: int,
        period_ns: int,
        wall_period: float,
        realtime: bool,
        window: int = 2000,
    ) -> None:
        """Args: the actuators a lockstep tick waits for; the wall seconds a tick waits for one of them,
        for its first answer, and for one whose publisher is alive; the sim time [ns] after which a
        silent actuator is in its safe state; one tick [ns] and its wall duration [s] (realtime:
        period / realtime_factor); realtime stepping
        (late commands are taken when they are the newest); how many recent ticks the timing figures
        cover."""
        self.lockstep = tuple(lockstep)
        if not self.lockstep or any(a not in ACTUATORS for a in self.lockstep):
            raise ValueError(f"lockstep actuators must be some of {ACTUATORS}")
        timeouts = (wait_timeout, first_wait_timeout, live_wait_timeout, wall_period)
        if not min(timeouts) > 0.0 or min(command_timeout_ns, period_ns) <= 0:
            raise ValueError("timeouts and periods must be positive")
        self.wait_timeout, self.first_wait_timeout = wait_timeout, first_wait_timeout
        self.live_wait_timeout = live_wait_timeout
        self.command_timeout_ns = command_timeout_ns
        self.period_ns, self.wall_period, self.realtime = period_ns, wall_period, realtime
        self._condition = threading.Condition()
        self._last_closed: int | None = None
        self._actuators = {name: _Actuator() for name in ACTUATORS}
        self._open: int | None = None  # the tick whose joint_states is out and not yet stepped
        self._published: dict[int, float] = {}  # wall time each recent tick's joint_states went out
        self._answered_at: dict[int, dict[str, float]] = {}  # arrival wall time per actuator of recent ticks
        self.stamped_thrust_seen = False
        self.refused: Counter[tuple[str, Refusal]] = Counter()
        self.ticks = 0
        self.unanswered_ticks = 0  # a tick stepped while some lockstep actuator had not answered it
        self.ticks_in_time = 0  # every lockstep actuator answered before the step, within one period
        # every lockstep actuator's first command for the tick came within one period of its joint_states,
        # before the step or after it (realtime: then it acts from the next tick); judged a tick later
        self.ticks_within_period = 0
        self.latency: dict[str, deque[float]] = {a: deque(maxlen=window) for a in ACTUATORS}  # [s, wall]
        self.age: deque[float] = deque(maxlen=window)  # [s of sim time] of the commands applied, worst actuator
        self.tick_intervals: deque[float] = deque(maxlen=window)  # [s, wall] between joint_states

    # -- the stepping loop ---------------------------------------------------------------------------
    def open(self, tick: int, wall: float | None = None) -> None:
        """Tick `tick` [ns]: its joint_states has just been published (at wall time `wall`)."""
        wall = time.monotonic() if wall is None else wall
        with self._condition:
            if self._published:
                last = max(self._published)
                self.tick_intervals.append(wall - self._published[last])
            self._open = tick
            self._published[tick] = wall
            self._answered_at[tick] = {}
            horizon = tick - 64 * self.period_ns
            for stamp in [s for s in self._published if s < horizon]:
                del self._published[stamp]
                self._answered_at.pop(stamp, None)

    def wait(self) -> list[str]:
        """Lockstep: block until every awaited actuator answered the open tick or its timeout passes
        (`first_wait_timeout` for one that has never answered nor been silenced, else `wait_timeout`;
        at least `live_wait_timeout` while its publisher is alive, judged again when that changes);
        returns the actuators that did not answer (they become silent). When every actuator is silent
        the tick waits for any of them: a stack that answers nothing does not make the simulator race
        ahead."""
        start = time.monotonic()
        with self._condition:
            while missing := self._missing():
                timeout = max(self._timeout_of(name) for name in missing)
                remaining = start + timeout - time.monotonic()
                if remaining <= 0.0:
                    break
                self._condition.wait(remaining)
            for name in missing:
                self._actuators[name].silent = self._actuators[name].started = True
            return missing

    def _timeout_of(self, name: str) -> float:
        a = self._actuators[name]
        timeout = self.wait_timeout if a.started else self.first_wait_timeout
        return max(timeout, self.live_wait_timeout) if a.live_topics else timeout

    def _missing(self) -> list[str]:
        awaited = [name for name in self.lockstep if not self._actuators[name].silent]
        if not awaited:  # all silent: wait until one of them answers
            if any(self._actuators[name].answered == self._open for name in self.lockstep):
                return []
            return list(self.lockstep)
        return [name for name in awaited if self._actuators[name].answered != self._open]

    def close(self, tick: int) -> dict[str, Array | None]:
        """The open tick `tick` is being stepped: the command of each actuator for [tick, tick + 1), or
        None when the actuator is in its safe state (no valid command for command_timeout of sim time)."""
        with self._condition:
            self.ticks += 1
            answered = self._answered_at.get(tick, {})
            if any(name not in answered for name in self.lockstep):
                self.unanswered_ticks += 1
            elif self._within_period(tick):  # before the step: only the answers that came before it are in
                self.ticks_in_time += 1
            if self._last_closed is not None and self._last_closed in self._published:
                self.ticks_within_period += self._within_period(self._last_closed)
            commands: dict[str, Array | None] = {}
            ages = []
            for name, actuator in self._actuators.items():
                fresh = (
                    actuator.last_valid_tick is not None and tick - actuator.last_valid_tick < self.command_timeout_ns
                )
                commands[name] = actuator.values if fresh else None
                if fresh and actuator.stamp is not None:
                    ages.append((tick - actuator.stamp) * 1e-9)
            if ages:
                self.age.append(max(ages))
            self._open, self._last_closed = None, tick
            return commands

    def _within_period(self, tick: int) -> bool:
        """Whether every lockstep actuator's first command for `tick` came within one period of its
        joint_states. Judged when the next tick is stepped: by then that period is over, unless the
        simulator itself took longer than a period between the two (a tick judged early counts out)."""
        answered = self._answered_at.get(tick, {})
        return all(
            name in answered and answered[name] - self._published[tick] <= self.wall_period for name in self.lockstep
        )

    def in_safe_state(self, tick: int) -> list[str]:
        """The actuators without a valid command for command_timeout at tick `tick`."""
        with self._condition:
            return [
                name
                for name, a in self._actuators.items()
                if a.last_valid_tick is None or tick - a.last_valid_tick >= self.command_timeout_ns
            ]

    # -- the executor thread -------------------------------------------------------------------------
    def set_live(self, actuator: str, topic: str, live: bool) -> None:
        """Whether a writer of `actuator`'s command `topic` is alive by DDS liveliness (alive_count > 0
        of a reader that requests a lease); a wait under way takes the change at once."""
        with self._condition:
            a = self._actuators[actuator]
            a.live_topics = a.live_topics | {topic} if live else a.live_topics - {topic}
            self._condition.notify_all()

    def offer(self, actuator: str, stamp: int | None, values: Array, wall: float | None = None) -> Refusal | None:
        """A valid command for `actuator` stamped `stamp` [ns] (None: unstamped v1 thrust) arrived at
        wall time `wall`. Returns None when it answers the open tick, else why it does not (counted; a
        late command is still taken in realtime when it is the newest)."""
        wall = time.monotonic() if wall is None else wall
        with self._condition:
            a = self._actuators[actuator]
            if stamp is None:
                if self.stamped_thrust_seen:
                    return self._refuse(actuator, Refusal.UNSTAMPED)
                stamp = self._open if self._open is not None else self._last_closed
            elif actuator == THRUSTERS:
                self.stamped_thrust_seen = True
            if stamp is None or stamp not in self._published:
                return self._refuse(actuator, Refusal.FOREIGN)
            if stamp == self._open:
                if a.answered == stamp:
                    return self._refuse(actuator, Refusal.DUPLICATE)
                a.answered = stamp
                self._answered_at[stamp][actuator] = wall
                self.latency[actuator].append(wall - self._published[stamp])
                self._take(a, stamp, values)
                if not self._missing():
                    self._condition.notify_all()
                return None
            if actuator not in self._answered_at[stamp]:  # its first command for that tick, after the step
                self._answered_at[stamp][actuator] = wall
                self.latency[actuator].append(wall - self._published[stamp])
            if self.realtime and (a.stamp is None or stamp > a.stamp):
                self._take(a, stamp, values)
            a.silent = False  # it is alive: the next ticks wait for it again
            return self._refuse(actuator, Refusal.LATE)

    def _refuse(self, actuator: str, refusal: Refusal) -> Refusal:
        self.refused[(actuator, refusal)] += 1
        return refusal

    @staticmethod
    def _take(a: _Actuator, stamp: int, values: Array) -> None:
        a.values, a.stamp, a.silent, a.started = values, stamp, False, True
        if a.last_valid_tick is None or stamp > a.last_valid_tick:
            a.last_valid_tick = stamp

    # -- figures ---------------------------------------------------------------------------------------
    def timing(self) -> dict[str, object]:
        """Latency [s] of each actuator's first command for a tick after its joint_states (late ones
        too), age [s] of the commands applied, tick interval jitter [s] (|interval - wall period|), and the counts."""
        with self._condition:
            latencies = [v for values in self.latency.values() for v in values]
            return {
                "ticks": self.ticks,
                "unanswered_ticks": self.unanswered_ticks,
                "ticks_answered_in_time": self.ticks_in_time,
                "ticks_answered_within_a_period": self.ticks_within_period,
                "latency": percentiles(latencies),
                "latency_by_actuator": {a: percentiles(v) for a, v in self.latency.items()},
                "age": percentiles(self.age),
                "jitter": percentiles(abs(i - self.wall_period) for i in self.tick_intervals),
                "refused": {f"{a} {r.value}": n for (a, r), n in sorted(self.refused.items(), key=lambda x: x[0][0])},
                "silent": [name for name, a in self._actuators.items() if a.silent],
                "live": [name for name, a in self._actuators.items() if a.live_topics],
            }
