"""iauv_control.pid: the SISO PIDs of eqs 32 and 35 with anti-windup."""

from __future__ import annotations

import numpy as np
import pytest

from iauv_control.pid import PidGains, VectorPid


def test_pid_integral_is_bounded_and_stops_when_saturated() -> None:
    gains = PidGains(np.array([1.0]), np.array([1.0]), np.array([0.0]), np.array([2.0]), np.array([1.5]))
    pid = VectorPid(gains)
    for _ in range(1000):
        u = pid.update(np.array([10.0]), np.array([0.0]), 0.01)
    assert u == pytest.approx([2.0]) and abs(pid.integral[0]) <= 1.5 + 1e-12
    pid.reset()
    for _ in range(100):
        u = pid.update(np.array([0.1]), np.array([0.0]), 0.01)
    assert pid.integral[0] == pytest.approx(0.1)
