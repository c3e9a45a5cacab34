"""The actuators' delay: the commands that answered tick k drive the actuators from tick k + ticks.
Pure.

A vehicle's commands never act the instant they are computed: they travel a bus, wait for the drives'
next cycle and ramp their currents. In lockstep the simulator applies the commands of a tick to that
tick's step, with no delay at all; a free-running world applies a command that comes too late one or
more ticks later. The delay line makes that latency part of the scenario, the same in every run:
at tick j the actuators take the commands that answered tick max(j - ticks, 0).
"""

from __future__ import annotations

from collections import deque
from typing import Generic, TypeVar

Commands = TypeVar("Commands")


class ActuationDelay(Generic[Commands]):
    def __init__(self, ticks: int) -> None:
        """Args: the delay [ticks] (0: each tick's commands act at that tick)."""
        if ticks < 0:
            raise ValueError("the actuation delay cannot be negative")
        self.ticks = ticks
        self._line: deque[Commands] = deque(maxlen=ticks + 1)

    def __call__(self, commands: Commands) -> Commands:
        """The commands that answered this tick in; those that act at it out."""
        self._line.append(commands)
        return self._line[0]
