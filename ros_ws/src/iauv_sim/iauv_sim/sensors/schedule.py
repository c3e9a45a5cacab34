"""When each sensor samples: rates on the grid of control ticks. Pure."""

from __future__ import annotations

import math


class RateSchedule:
    """Samples at the configured rate on a grid of ticks of `tick` seconds.

    A sample is due at the first tick at or after each multiple of 1/rate, so that the long-run rate is
    exact even when 1/rate is not a whole number of ticks (the jitter is then at most one tick).
    """

    def __init__(self, rate: float, tick: float) -> None:
        if not rate > 0.0 or not tick > 0.0:
            raise ValueError("rates and the tick must be positive")
        self.period = 1.0 / rate
        self.tick = tick
        self.next_time = 0.0

    def due(self, time: float) -> bool:
        """True if a sample is due at the tick `time` [s]; advances the schedule."""
        if time + 1e-9 * self.tick < self.next_time:
            return False
        # Skip whole periods missed (e.g. after a time jump) so that due() is true once per tick at most.
        periods = max(1, math.floor((time - self.next_time) / self.period + 1e-9) + 1)
        self.next_time += periods * self.period
        return True
