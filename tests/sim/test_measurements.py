"""iauv_sim.sensors.measurements: the GPS, pressure, IMU and DVL models and their noise."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.geometry import quaternion_to_matrix

from iauv_sim.sensors.measurements import Imu, absolute_pressure, dvl_velocity, gps_fix
from tests.support.configuration import simulator

SENSORS = simulator().sensors


def test_gps_loses_its_fix_under_water_only_when_asked() -> None:
    rng = np.random.default_rng(0)
    config = SENSORS.gps
    assert gps_fix(np.array([0.0, 0.0, 0.0]), 5.0, config, rng).has_fix
    losing = config.model_copy(update={"lose_fix_underwater": True})
    assert not gps_fix(np.array([0.0, 0.0, 0.0]), 5.0, losing, rng).has_fix
    assert gps_fix(np.array([0.0, 0.0, 4.9]), 5.0, losing, rng).has_fix


def test_gps_altitude_is_the_antennas_height_above_the_surface() -> None:
    quiet = SENSORS.gps.model_copy(update={"horizontal_sigma": 0.0, "vertical_sigma": 0.0})
    assert gps_fix(np.array([3.0, 4.0, 1.5]), 5.0, quiet, np.random.default_rng(0)).altitude == pytest.approx(-3.5)


def test_pressure_is_hydrostatic_with_the_configured_noise() -> None:
    rng = np.random.default_rng(1)
    config = SENSORS.pressure
    samples = np.array([absolute_pressure(5.0, 1025.0, 9.81, config, rng)[0] for _ in range(20000)])
    sigma = 1025.0 * 9.81 * config.depth_sigma
    assert samples.mean() == pytest.approx(config.atmospheric_pressure + 1025.0 * 9.81 * 5.0, abs=4 * sigma / 141.0)
    assert samples.std() == pytest.approx(sigma, rel=0.02)


def test_imu_orientation_noise_has_the_configured_sigma_per_axis() -> None:
    rng = np.random.default_rng(2)
    imu = Imu(SENSORS.imu)
    truth = np.array([0.0, 0.0, math.sin(0.3), math.cos(0.3)])
    rotation = quaternion_to_matrix(truth)
    angles = [
        pin.log3(rotation.T @ quaternion_to_matrix(imu.sample(truth, np.zeros(3), np.zeros(3), rng).orientation))
        for _ in range(20000)
    ]
    assert np.std(angles, axis=0) == pytest.approx([SENSORS.imu.orientation_sigma] * 3, rel=0.03)


def test_gyro_bias_random_walk_drifts_only_when_configured() -> None:
    rng = np.random.default_rng(3)
    quiet = SENSORS.imu.model_copy(
        update={"orientation_sigma": 0.0, "gyro_noise_density": 0.0, "accel_noise_density": 0.0}
    )
    still = Imu(quiet.model_copy(update={"gyro_bias": [0.01, 0.0, 0.0]}))
    walking = Imu(quiet.model_copy(update={"gyro_bias_random_walk": 1e-3}))
    for _ in range(10000):
        a = still.sample(np.array([0, 0, 0, 1.0]), np.zeros(3), np.zeros(3), rng).angular_velocity
        walking.sample(np.array([0, 0, 0, 1.0]), np.zeros(3), np.zeros(3), rng)
    assert a == pytest.approx([0.01, 0.0, 0.0])
    assert 1e-4 < np.linalg.norm(walking.bias) < 0.05  # 100 s of a 1e-3 rad/s/sqrt(s) walk


def test_dvl_reports_nothing_without_bottom_lock() -> None:
    rng = np.random.default_rng(4)
    config = SENSORS.dvl.model_copy(update={"minimum_altitude": 0.5})
    assert dvl_velocity(np.zeros(3), 0.3, config, rng) is None
    assert dvl_velocity(np.zeros(3), 5.0, config, rng) is not None
