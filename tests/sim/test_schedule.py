"""iauv_sim.sensors.schedule: sampling rates on the grid of ticks, in integer arithmetic."""

from __future__ import annotations

import pytest

from iauv_sim.sensors.schedule import RateSchedule

TICK = 10_000_000  # 10 ms


@pytest.mark.parametrize("rate", [100.0, 50.0, 30.0, 10.0, 7.0])
def test_rate_schedule_keeps_the_long_run_rate(rate: float) -> None:
    schedule = RateSchedule(rate, TICK)
    samples = sum(schedule.due(k) for k in range(2000))
    assert samples == pytest.approx(rate * 20.0, abs=1.0)


def test_a_stream_at_the_tick_rate_is_due_at_every_tick_for_ten_minutes() -> None:
    """The schedule decided in floating point skipped the joint_states of the tick at 23.39 s."""
    schedule = RateSchedule(100.0, TICK)
    assert all(schedule.due(k) for k in range(60_000))


def test_ten_hertz_samples_fall_on_every_tenth_tick_from_the_first() -> None:
    schedule = RateSchedule(10.0, TICK)
    assert [k for k in range(100_000) if schedule.due(k)] == list(range(0, 100_000, 10))


def test_a_rate_faster_than_the_tick_is_refused() -> None:
    with pytest.raises(ValueError, match="faster than the tick"):
        RateSchedule(200.0, TICK)
