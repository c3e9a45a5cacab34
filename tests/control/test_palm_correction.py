"""The palm's error integral (iauv_control.palm_correction) against a joint loop that lags."""

from __future__ import annotations

import numpy as np
import pytest

from iauv_control.palm_correction import PalmCorrection, PalmCorrectionGains

PERIOD = 0.01


def test_a_steady_lag_is_taken_up_with_the_time_constant_of_the_gain() -> None:
    """The joints leave the palm 1 cm behind whatever they are asked: the correction asks 1 cm more,
    and after five time constants (2.5 s at 2/s) the measured palm is on its reference within 0.1 mm."""
    correction = PalmCorrection(PalmCorrectionGains(integral_gain=2.0, limit=0.05), PERIOD)
    reference, lag = np.array([0.3, 0.5, -0.4]), np.array([0.0, -0.008, 0.006])
    measured = reference - lag
    halfway = None
    for k in range(250):
        measured = reference + correction.offset - lag
        correction.update(reference, measured)
        if halfway is None and np.linalg.norm(correction.offset - lag) < 0.5 * np.linalg.norm(lag):
            halfway = (k + 1) * PERIOD
    assert np.linalg.norm(reference + correction.offset - lag - reference) < 1e-4
    assert halfway == pytest.approx(np.log(2.0) / 2.0, abs=0.02)  # first order, time constant 1 / K_i


def test_the_correction_stops_at_its_limit_and_starts_again_from_zero() -> None:
    correction = PalmCorrection(PalmCorrectionGains(integral_gain=2.0, limit=0.05), PERIOD)
    for _ in range(1000):  # a palm held 20 cm away (by the floor, a joint limit): no windup
        offset = correction.update(np.array([0.2, 0.0, 0.0]), np.zeros(3))
    assert np.linalg.norm(offset) == pytest.approx(0.05)
    assert offset[0] == pytest.approx(0.05)
    offset = correction.update(np.zeros(3), np.array([0.2, 0.0, 0.0]))  # and it unwinds at once
    assert offset[0] < 0.05
    correction.reset()
    assert not np.any(correction.offset)


def test_a_zero_gain_leaves_the_goal_alone_and_bad_settings_are_refused() -> None:
    correction = PalmCorrection(PalmCorrectionGains(integral_gain=0.0, limit=0.05), PERIOD)
    assert not np.any(correction.update(np.ones(3), np.zeros(3)))
    with pytest.raises(ValueError, match="integral gain"):
        PalmCorrection(PalmCorrectionGains(integral_gain=-1.0, limit=0.05), PERIOD)
    with pytest.raises(ValueError, match="period"):
        PalmCorrection(PalmCorrectionGains(integral_gain=1.0, limit=0.05), 0.0)
