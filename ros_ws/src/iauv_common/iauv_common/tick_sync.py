"""Which tick a node answers, and when (docs/interfaces.md, "Stepping"). Pure.

A tick is identified by its stamp (sim time, integer ns): the simulator's joint_states. A node
answers the newest tick once every input it requires for that tick is in:
  - same-tick streams: an input stamped with the tick itself (the navigation estimate of the tick);
  - previous-tick streams: an input stamped with the tick before (the mission phase the sequencer
    published for it), so that the node producing it is never on the critical path of a tick;
  - frames: every camera frame announced (camera_info) before the tick must have its perception
    result, which the node then uses from the first tick after the frame.
In lockstep these rules make every answer depend on exactly the same inputs in every run. A newer
tick makes an unanswered older one moot: no tick is ever answered late, and no queue of stale ticks
builds up. What to do when inputs stay missing (realtime) is the node's decision (ros.ticked_node).
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable
from typing import Generic, TypeVar

Value = TypeVar("Value")


class StampedBuffer(Generic[Value]):
    """Values keyed by their stamp [ns], kept in stamp order and pruned behind a horizon. Inputs come
    in stamp order almost always, so adding, finding and pruning are O(1) or O(log n)."""

    def __init__(self) -> None:
        self._items: dict[int, Value] = {}
        self._stamps: list[int] = []  # sorted

    def add(self, stamp: int, value: Value) -> None:
        if stamp not in self._items:
            if not self._stamps or stamp > self._stamps[-1]:
                self._stamps.append(stamp)
            else:
                bisect.insort(self._stamps, stamp)
        self._items[stamp] = value

    def at(self, stamp: int) -> Value | None:
        return self._items.get(stamp)

    def latest_at_or_before(self, stamp: int) -> tuple[int, Value] | None:
        """The value with the newest stamp <= `stamp`, with its stamp."""
        index = bisect.bisect_right(self._stamps, stamp)
        if index == 0:
            return None
        key = self._stamps[index - 1]
        return key, self._items[key]

    def nearest(self, stamp: int, within: int) -> tuple[int, Value] | None:
        """The value whose stamp is nearest `stamp` (the earlier one of two as near), if it is no more
        than `within` [ns] away, with its stamp."""
        index = bisect.bisect_left(self._stamps, stamp)
        candidates = [self._stamps[i] for i in (index - 1, index) if 0 <= i < len(self._stamps)]
        if not candidates:
            return None
        key = min(candidates, key=lambda k: (abs(k - stamp), k))
        return (key, self._items[key]) if abs(key - stamp) <= within else None

    def prune(self, before: int) -> None:
        """Forget every value stamped before `before`."""
        index = bisect.bisect_left(self._stamps, before)
        if index:
            for key in self._stamps[:index]:
                del self._items[key]
            del self._stamps[:index]

    def keep_through(self, stamp: int | None) -> None:
        """Forget every value stamped after `stamp` (every value when it is None)."""
        index = 0 if stamp is None else bisect.bisect_right(self._stamps, stamp)
        for key in self._stamps[index:]:
            del self._items[key]
        del self._stamps[index:]

    def stamps(self) -> list[int]:
        return list(self._stamps)

    def __len__(self) -> int:
        return len(self._items)


class TickSynchronizer:
    def __init__(
        self,
        same_tick: Iterable[str] = (),
        previous_tick: Iterable[str] = (),
        frames: bool = False,
        tick_period: Iterable[str] = (),
    ) -> None:
        """Args: the streams required at the tick's own stamp and at the previous tick's; whether
        announced camera frames must have their perception result before the next tick; the sensor
        streams of which one sample stamped within the tick's period (after the previous tick, at or
        before this one) is required: a sensor at the tick rate whose stamps may lag the tick's."""
        self.same_tick = frozenset(same_tick)
        self.previous_tick = frozenset(previous_tick)
        self.tick_period = frozenset(tick_period)
        self.frames = frames
        self.reset()

    def reset(self) -> None:
        """Forget every tick and input (a restarted simulator)."""
        self.tick: int | None = None  # the newest tick
        self.previous: int | None = None  # the tick before it
        self.answered: int | None = None
        self.arrived: dict[str, int] = {}
        self.announced: set[int] = set()
        self.done: set[int] = set()

    def start_tick(self, stamp: int) -> bool:
        """joint_states of tick `stamp` arrived. False (and nothing changes) if it is not newer than the
        newest tick."""
        if self.tick is not None and stamp <= self.tick:
            return False
        self.previous, self.tick = self.tick, stamp
        return True

    def note(self, stream: str, stamp: int) -> None:
        """An input of `stream` stamped `stamp` arrived."""
        if self.arrived.get(stream, -1) < stamp:
            self.arrived[stream] = stamp

    def announce(self, stamp: int) -> None:
        """A camera frame stamped `stamp` exists: its perception result is due before the next tick."""
        if self.frames and stamp not in self.done:
            self.announced.add(stamp)

    def frame_done(self, stamp: int) -> None:
        """The perception result of the frame stamped `stamp` is in. Frames announced before it whose
        result has not come never will: the pose estimator answers frames in order, so it never got
        their images (lost while it was stopped or behind); they are waited for no longer."""
        self.announced = {s for s in self.announced if s > stamp}
        self.done.add(stamp)
        if len(self.done) > 64:  # only recent frames can still be announced late
            self.done = set(sorted(self.done)[-32:])

    def give_up_frames(self) -> list[int]:
        """The frames announced before the newest tick whose perception result has not come: taken as
        lost (their images never reached the pose estimator) and waited for no longer. Their stamps
        [ns]; a result that comes after all is still taken (frame_done)."""
        t = self.tick if self.tick is not None else -1
        lost = sorted(s for s in self.announced if s < t)
        self.announced -= set(lost)
        return lost

    def missing(self) -> list[str]:
        """What the newest tick still waits for (empty when it can be answered)."""
        t = self.tick
        if t is None:
            return ["joint_states"]
        waiting = [s for s in sorted(self.same_tick) if self.arrived.get(s, -1) < t]
        after = self.previous if self.previous is not None else -1
        waiting += [s for s in sorted(self.tick_period) if self.arrived.get(s, -1) <= after]
        if self.previous is not None:
            waiting += [s for s in sorted(self.previous_tick) if self.arrived.get(s, -1) < self.previous]
        waiting += [f"perception of the frame at {s * 1e-9:.3f} s" for s in sorted(self.announced) if s < t]
        return waiting

    def ready(self) -> int | None:
        """The tick to answer now, or None."""
        if self.tick is None or self.tick == self.answered:
            return None
        return self.tick if not self.missing() else None

    def pending(self) -> int | None:
        """The newest tick, if it is not answered yet."""
        return None if self.tick is None or self.tick == self.answered else self.tick

    def answer(self, stamp: int) -> None:
        self.answered = stamp
        self.announced = {s for s in self.announced if s >= stamp}
