"""The simulator's pure modules: command validation, lockstep gate, rates, sensor models, geodesy."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from iauv_sim.commands import Fault, validate_efforts, validate_thrust
from iauv_sim.lockstep import LockstepGate
from iauv_sim.sensors.measurements import (
    DvlConfig,
    GpsConfig,
    Imu,
    ImuConfig,
    PressureConfig,
    absolute_pressure,
    dvl_velocity,
    gps_fix,
    local_to_geodetic,
)
from iauv_sim.sensors.schedule import RateSchedule

JOINTS = ["a", "b", "c"]


def test_valid_commands_are_reordered_to_the_simulators_order() -> None:
    verdict = validate_efforts(["c", "a", "b"], [3.0, 1.0, 2.0], JOINTS)
    assert verdict.fault is None and verdict.values.tolist() == [1.0, 2.0, 3.0]
    assert validate_thrust([1.0] * 6, 6).values.tolist() == [1.0] * 6


@pytest.mark.parametrize(
    ("names", "efforts", "fault"),
    [
        (["a", "b", "c"], [1.0, float("nan"), 0.0], Fault.NON_FINITE),
        (["a", "b", "c"], [1.0, float("inf"), 0.0], Fault.NON_FINITE),
        (["a", "b", "x"], [1.0, 2.0, 3.0], Fault.UNKNOWN_JOINT),
        (["a", "b"], [1.0, 2.0], Fault.MISSING_JOINT),
        (["a", "a", "b"], [1.0, 2.0, 3.0], Fault.REPEATED_JOINT),
        (["a", "b", "c"], [1.0, 2.0], Fault.LENGTH_MISMATCH),
    ],
)
def test_bad_effort_commands_are_rejected_with_their_fault(names, efforts, fault) -> None:
    verdict = validate_efforts(names, efforts, JOINTS)
    assert verdict.values is None and verdict.fault is fault


def test_bad_thrust_commands_are_rejected() -> None:
    assert validate_thrust([1.0] * 5, 6).fault is Fault.WRONG_LENGTH
    assert validate_thrust([1.0] * 5 + [float("nan")], 6).fault is Fault.NON_FINITE


def test_lockstep_gate_waits_for_every_topic_with_the_ticks_stamp() -> None:
    gate = LockstepGate(["t1", "t2"], timeout=2.0)
    gate.open(100)
    assert not gate.arrived("t2", 99)  # a stale command does not answer the tick
    assert gate.arrived("t1", None)
    assert not gate.arrived("t1", None)  # only the first message per topic counts

    def late() -> None:
        time.sleep(0.05)
        gate.arrived("t2", 100)

    threading.Thread(target=late).start()
    start = time.monotonic()
    assert gate.wait() == []
    assert time.monotonic() - start < 1.0
    assert (gate.answered_ticks, gate.missed_ticks) == (1, 0)


def test_lockstep_gate_counts_a_missed_tick_after_the_timeout() -> None:
    gate = LockstepGate(["t1", "t2"], timeout=0.05)
    gate.open(0)
    gate.arrived("t1", None)
    assert gate.wait() == ["t2"]
    assert gate.missed_ticks == 1
    assert not gate.arrived("t2", 0)  # arrivals between ticks answer nothing


@pytest.mark.parametrize("rate", [100.0, 50.0, 30.0, 10.0, 7.0])
def test_rate_schedule_keeps_the_long_run_rate(rate: float) -> None:
    schedule = RateSchedule(rate, 0.01)
    samples = sum(schedule.due(k * 0.01) for k in range(2000))
    assert samples == pytest.approx(rate * 20.0, abs=1.0)


def test_geodetic_conversion_uses_the_local_radii_of_curvature() -> None:
    latitude, longitude, altitude = local_to_geodetic(0.0, 1000.0, -3.0, 44.0, 9.0)
    # One minute of latitude is about 1852 m; at 44 deg the meridian radius is 6367.9 km.
    assert (latitude - 44.0) * 60.0 == pytest.approx(1000.0 / 1852.0, rel=5e-3)
    assert altitude == -3.0
    _, longitude, _ = local_to_geodetic(1000.0, 0.0, 0.0, 44.0, 9.0)
    assert (longitude - 9.0) == pytest.approx(
        math.degrees(1000.0 / (6388838.0 * math.cos(math.radians(44.0)))), rel=1e-4
    )


def test_gps_loses_its_fix_under_water_only_when_asked() -> None:
    rng = np.random.default_rng(0)
    config = GpsConfig(10.0, 1.2, 2.4, 44.0, 9.0, False, 0.2)
    assert gps_fix(np.array([0.0, 0.0, 0.0]), 5.0, config, rng).has_fix
    losing = GpsConfig(10.0, 1.2, 2.4, 44.0, 9.0, True, 0.2)
    assert not gps_fix(np.array([0.0, 0.0, 0.0]), 5.0, losing, rng).has_fix
    assert gps_fix(np.array([0.0, 0.0, 4.9]), 5.0, losing, rng).has_fix


def test_pressure_is_hydrostatic_with_the_configured_noise() -> None:
    rng = np.random.default_rng(1)
    config = PressureConfig(10.0, 0.3, 101325.0)
    samples = np.array([absolute_pressure(5.0, 1025.0, 9.81, config, rng)[0] for _ in range(20000)])
    assert samples.mean() == pytest.approx(101325.0 + 1025.0 * 9.81 * 5.0, abs=4 * 3017.0 / math.sqrt(20000))
    assert samples.std() == pytest.approx(1025.0 * 9.81 * 0.3, rel=0.02)


def test_imu_orientation_noise_has_the_configured_sigma_per_axis() -> None:
    rng = np.random.default_rng(2)
    config = ImuConfig(100.0, math.radians(0.1), 1e-4, 6e-4, (0.0, 0.0, 0.0), 0.0)
    imu = Imu(config)
    angles = []
    truth = np.array([0.0, 0.0, math.sin(0.3), math.cos(0.3)])
    for _ in range(20000):
        q = imu.sample(truth, np.zeros(3), np.array([0.0, 0.0, 9.81]), rng).orientation
        # error rotation truth^-1 * q, small angle ~ 2 * vector part
        conjugate = np.array([-truth[0], -truth[1], -truth[2], truth[3]])
        x, y, z, w = conjugate
        bx, by, bz, bw = q
        error = np.array(
            [w * bx + x * bw + y * bz - z * by, w * by - x * bz + y * bw + z * bx, w * bz + x * by - y * bx + z * bw]
        )
        angles.append(2.0 * error)
    assert np.std(angles, axis=0) == pytest.approx([math.radians(0.1)] * 3, rel=0.03)


def test_gyro_bias_random_walk_drifts_only_when_configured() -> None:
    rng = np.random.default_rng(3)
    still = Imu(ImuConfig(100.0, 0.0, 0.0, 0.0, (0.01, 0.0, 0.0), 0.0))
    walking = Imu(ImuConfig(100.0, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), 1e-3))
    for _ in range(10000):
        a = still.sample(np.array([0, 0, 0, 1.0]), np.zeros(3), np.zeros(3), rng).angular_velocity
        walking.sample(np.array([0, 0, 0, 1.0]), np.zeros(3), np.zeros(3), rng)
    assert a == pytest.approx([0.01, 0.0, 0.0])
    assert 1e-4 < np.linalg.norm(walking.bias) < 0.05  # 100 s of a 1e-3 rad/s/sqrt(s) walk


def test_dvl_reports_nothing_without_bottom_lock() -> None:
    rng = np.random.default_rng(4)
    config = DvlConfig(10.0, 0.001, 0.5, 80.0)
    assert dvl_velocity(np.zeros(3), 0.3, config, rng) is None
    assert dvl_velocity(np.zeros(3), 5.0, config, rng) is not None
