"""When each sensor samples: rates on the grid of ticks, decided in integer arithmetic. Pure.

Tick k is sim time k * period (integer nanoseconds). Sample n of a stream at rate f is due at the first
tick at or after n / f, n = 0, 1, ...: the long-run rate is exact, the jitter at most one tick, and
the decision is exact at any time (a schedule accumulated in floating point drifts against the
integrator's time: at 23.39 s it once skipped a joint_states). docs/interfaces.md, "Stepping", states
this rule for every stream.
"""

from __future__ import annotations

from fractions import Fraction


class RateSchedule:
    def __init__(self, rate: float, period_ns: int) -> None:
        """Args: rate [Hz] (as a fraction with a denominator up to 1e6); period_ns: one tick [ns]."""
        if not rate > 0.0 or period_ns <= 0:
            raise ValueError("rates and the tick must be positive")
        self.samples_per_tick = Fraction(rate).limit_denominator(1_000_000) * Fraction(period_ns, 1_000_000_000)
        if self.samples_per_tick > 1:
            raise ValueError(f"a rate of {rate} Hz is faster than the tick")

    def samples_through(self, tick: int) -> int:
        """How many samples are due at ticks 0..tick."""
        return int(tick * self.samples_per_tick) + 1

    def due(self, tick: int) -> bool:
        """True if a sample is due at tick number `tick` (>= 0)."""
        return tick == 0 or self.samples_through(tick) > self.samples_through(tick - 1)
