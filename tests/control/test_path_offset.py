"""iauv_control.path_offset: the path's sideways move towards the arm's design distance from the
object, with its deadband and limit, reached smoothly and held once the target stops changing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_control.path_offset import PathOffset, PathOffsetSettings, target_offset

SETTINGS = PathOffsetSettings(design=0.45, deadband=0.03, limit=0.15, time_constant=1.0)
PERIOD = 0.01


def run(offset: PathOffset, seconds: float) -> tuple[list[float], list[float]]:
    samples = [offset.step() for _ in range(round(seconds / PERIOD))]
    return [s[0] for s in samples], [s[1] for s in samples]


def test_the_target_is_the_deviation_beyond_the_deadband_and_within_the_limit() -> None:
    assert target_offset(SETTINGS, 0.45) == 0.0
    assert target_offset(SETTINGS, 0.47) == 0.0  # inside the deadband: the path stays straight
    assert target_offset(SETTINGS, 0.35) == pytest.approx(-0.07)  # 0.1 m nearer: 0.07 m to the right
    assert target_offset(SETTINGS, 0.55) == pytest.approx(0.07)
    assert target_offset(SETTINGS, 1.45) == pytest.approx(0.15)  # the limit
    assert target_offset(SETTINGS, -0.45) == pytest.approx(-0.15)  # on the other side: as far as allowed


def test_an_object_nearer_the_path_moves_the_path_away_from_it_smoothly_and_without_overshoot() -> None:
    offset = PathOffset(SETTINGS, PERIOD)
    offset.aim(np.array([0.0, 0.0, 0.0]), 0.0, np.array([3.0, 0.35, -0.9]))
    positions, rates = run(offset, 8.0)
    assert positions[-1] == pytest.approx(-0.07, abs=1e-3)  # 5.8 time constants: settled
    assert min(positions) >= -0.07 - 1e-9  # critically damped: no overshoot
    assert abs(rates[0]) < 1e-3  # the velocity reference starts from rest
    accelerations = np.diff(rates) / PERIOD
    assert np.max(np.abs(accelerations)) <= 0.07 / SETTINGS.time_constant**2 + 1e-9  # w^2 * the step
    assert positions[round(1.0 / PERIOD)] == pytest.approx(-0.07 * (1.0 - 2.0 / math.e), abs=2e-3)


def test_the_lateral_distance_is_measured_across_the_path_s_heading() -> None:
    offset = PathOffset(SETTINGS, PERIOD)
    heading = math.pi / 2  # path along world y: its left is -x
    offset.aim(np.array([1.0, 2.0, 0.0]), heading, np.array([1.0 - 0.60, 5.0, 0.0]))
    assert offset.target == pytest.approx(0.12)


def test_a_zero_limit_never_moves_the_path_and_bad_settings_are_refused() -> None:
    offset = PathOffset(PathOffsetSettings(0.45, 0.03, 0.0, 1.0), PERIOD)
    offset.aim(np.zeros(3), 0.0, np.array([3.0, 0.1, 0.0]))
    assert run(offset, 2.0)[0][-1] == 0.0
    with pytest.raises(ValueError):
        PathOffset(PathOffsetSettings(0.45, -0.01, 0.1, 1.0), PERIOD)
    with pytest.raises(ValueError):
        PathOffset(PathOffsetSettings(0.45, 0.03, 0.1, 0.0), PERIOD)
