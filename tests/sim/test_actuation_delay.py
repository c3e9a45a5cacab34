"""iauv_sim.actuation_delay: at tick j the actuators take the commands that answered tick max(j - d, 0)."""

from __future__ import annotations

import pytest

from iauv_sim.actuation_delay import ActuationDelay


@pytest.mark.parametrize("ticks", [0, 1, 3])
def test_the_commands_of_tick_k_act_at_tick_k_plus_the_delay(ticks: int) -> None:
    delay: ActuationDelay[int] = ActuationDelay(ticks)
    assert [delay(k) for k in range(10)] == [max(j - ticks, 0) for j in range(10)]


def test_a_negative_delay_is_refused() -> None:
    with pytest.raises(ValueError):
        ActuationDelay(-1)
