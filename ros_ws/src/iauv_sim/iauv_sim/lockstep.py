"""The lockstep protocol's bookkeeping (docs/interfaces.md, "Stepping"). Pure, thread-safe.

After the simulator publishes a tick's joint_states it opens the tick: the first command on each topic
of `lockstep_commands` that arrives afterwards (and, for JointState commands, carries the tick's
stamp) answers it. The tick closes when every topic answered or the wall-clock timeout passes; then
the tick is missed and the last valid commands are held.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterable


class LockstepGate:
    def __init__(self, topics: Iterable[str], timeout: float) -> None:
        self.topics = tuple(topics)
        if not self.topics:
            raise ValueError("lockstep needs at least one command topic")
        if not timeout > 0.0:
            raise ValueError("the lockstep timeout must be positive")
        self.timeout = timeout
        self._condition = threading.Condition()
        self._awaiting: set[str] = set()
        self._tick_stamp: int | None = None
        self.missed_ticks = 0
        self.answered_ticks = 0

    def open(self, stamp_ns: int) -> None:
        """The tick of sim time `stamp_ns` was published; start waiting for its commands."""
        with self._condition:
            self._tick_stamp = stamp_ns
            self._awaiting = set(self.topics)

    def arrived(self, topic: str, stamp_ns: int | None) -> bool:
        """A valid command arrived on `topic` (stamp_ns None for unstamped types). True if it answers the tick."""
        with self._condition:
            if self._tick_stamp is None or topic not in self._awaiting:
                return False
            if stamp_ns is not None and stamp_ns != self._tick_stamp:
                return False
            self._awaiting.discard(topic)
            if not self._awaiting:
                self._condition.notify_all()
            return True

    def wait(self) -> list[str]:
        """Block until the tick is answered or the timeout passes; returns the topics that did not answer
        (empty for an answered tick, otherwise the tick is counted missed)."""
        deadline = time.monotonic() + self.timeout
        with self._condition:
            while self._awaiting:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    break
                self._condition.wait(remaining)
            missing = sorted(self._awaiting)
            self._awaiting = set()
            self._tick_stamp = None
            if missing:
                self.missed_ticks += 1
            else:
                self.answered_ticks += 1
            return missing
