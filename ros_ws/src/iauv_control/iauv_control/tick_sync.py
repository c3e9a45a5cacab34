"""Which inputs a controller waits for before it answers a lockstep tick. Pure.

A tick is identified by its stamp (sim time, ns). A controller answers tick t once it has the tick's
joint_states and every other input it requires for t: inputs published by another node (navigation,
pose estimates, the mission phase) carry t in their stamp. Inputs required only on some ticks (the
pose estimate when the camera took a picture) are declared for that tick. A newer tick makes the
older ones moot (a missed tick is never answered late).
"""

from __future__ import annotations

from collections.abc import Iterable


class TickSynchronizer:
    def __init__(self, required: Iterable[str]) -> None:
        self.required = frozenset(required)
        self.tick: int | None = None
        self.arrived: dict[str, int] = {}
        self.extra: set[str] = set()
        self.answered: int | None = None

    def note(self, stream: str, stamp: int) -> None:
        """An input of `stream` stamped `stamp` arrived."""
        if self.arrived.get(stream, -1) < stamp:
            self.arrived[stream] = stamp

    def start_tick(self, stamp: int) -> None:
        """joint_states of tick `stamp` arrived."""
        if self.tick is None or stamp > self.tick:
            self.tick = stamp
            self.extra = set()
        self.note("joint_states", stamp)

    def require(self, stream: str, stamp: int) -> None:
        """`stream` is also required for tick `stamp` (and only that tick)."""
        if self.tick is None or stamp >= self.tick:
            if self.tick is None or stamp > self.tick:
                self.tick = stamp
                self.extra = set()
            self.extra.add(stream)

    def ready(self) -> int | None:
        """The tick to answer now, or None."""
        t = self.tick
        if t is None or t == self.answered:
            return None
        needed = self.required | self.extra | {"joint_states"}
        if all(self.arrived.get(stream, -1) >= t for stream in needed):
            return t
        return None

    def answer(self, stamp: int) -> None:
        self.answered = stamp
