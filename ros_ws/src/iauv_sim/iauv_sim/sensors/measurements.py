"""Sensor models of the I-AUV (paper, section "I-AUV model"): GPS, pressure, IMU, DVL.

Each function maps the true state to a measurement with the configured noise (iauv_sim.config) drawn
from the one seeded numpy Generator of the simulator. World is ENU (x east, z up); base_link is FLU.
Pure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from iauv_common.geodesy import local_to_geodetic
from iauv_common.geometry import matrix_to_quaternion, quaternion_to_matrix
from numpy.typing import NDArray

from iauv_sim.config import Dvl, Gps, ImuSensor, Pressure

Array = NDArray[np.float64]


@dataclass(frozen=True)
class GpsFix:
    latitude: float  # [deg]
    longitude: float  # [deg]
    altitude: float  # [m] above the sea surface (negative under water)
    has_fix: bool
    covariance: Array  # 3x3 ENU [m^2]


def gps_fix(antenna: Array, surface_z: float, config: Gps, rng: np.random.Generator) -> GpsFix:
    """A fix of the antenna at world position `antenna` [m], the sea surface at height `surface_z` [m]:
    the datum is the world origin's horizontal position on the surface, altitude 0 at the surface."""
    noise = rng.normal(0.0, 1.0, 3) * np.array(
        [config.horizontal_sigma, config.horizontal_sigma, config.vertical_sigma]
    )
    depth = surface_z - float(antenna[2])
    has_fix = not (config.lose_fix_underwater and depth > config.fix_depth)
    latitude, longitude = local_to_geodetic(
        float(antenna[0] + noise[0]), float(antenna[1] + noise[1]), config.datum_latitude, config.datum_longitude
    )
    covariance = np.diag([config.horizontal_sigma**2, config.horizontal_sigma**2, config.vertical_sigma**2])
    return GpsFix(latitude, longitude, float(antenna[2] - surface_z + noise[2]), has_fix, covariance)


def absolute_pressure(
    depth: float, rho: float, gravity: float, config: Pressure, rng: np.random.Generator
) -> tuple[float, float]:
    """Absolute pressure [Pa] at `depth` [m] (water density rho [kg/m^3], gravity [m/s^2]) with noise
    equivalent to depth_sigma, and its variance [Pa^2]."""
    sigma = rho * gravity * config.depth_sigma
    return config.atmospheric_pressure + rho * gravity * depth + float(rng.normal(0.0, sigma)), sigma * sigma


@dataclass(frozen=True)
class ImuKinematics:
    """The IMU's frame at one instant: what the strapdown increments are taken between."""

    time: float  # [s]
    rotation: Array  # imu_link -> world
    velocity: Array  # world velocity of the IMU's origin [m/s]


def strapdown_means(start: ImuKinematics, end: ImuKinematics, gravity: float) -> tuple[Array, Array]:
    """The true mean angular rate [rad/s] and mean specific force [m/s^2], both in imu_link, over one
    output period [start.time, end.time]: what an IMU that integrates at a high internal rate and
    outputs increments (the Xsens MTi's strapdown integration, dq and dv per output period) reports.
    The rate is the constant one that turns start.rotation into end.rotation; the specific force is the
    velocity increment plus gravity [m/s^2, z up], in the frame at the interval's middle attitude.
    Sampling the instantaneous values at 100 Hz instead would alias the arm's reaction torques (tens of
    Hz) into the navigation filter's prediction."""
    dt = end.time - start.time
    if not dt > 0.0:
        raise ValueError("the IMU's output period must be positive")
    increment = pin.log3(start.rotation.T @ end.rotation)
    middle = start.rotation @ pin.exp3(0.5 * increment)
    velocity_increment = (end.velocity - start.velocity) / dt + np.array([0.0, 0.0, gravity])
    return increment / dt, middle.T @ velocity_increment


@dataclass(frozen=True)
class ImuSample:
    orientation: Array  # quaternion (x, y, z, w) of imu_link in world (ENU, REP-145)
    angular_velocity: Array  # [rad/s] in imu_link, mean over the output period
    linear_acceleration: Array  # specific force [m/s^2] in imu_link (+g up at rest), mean over the period


class Imu:
    """The IMU with its optional gyro bias random walk (state kept between samples)."""

    def __init__(self, config: ImuSensor) -> None:
        self.config = config
        self.bias = np.asarray(config.gyro_bias, dtype=float).copy()

    def sample(
        self,
        orientation: Array,
        angular_velocity: Array,
        specific_force: Array,
        rng: np.random.Generator,
    ) -> ImuSample:
        """Measurements of the true orientation (quaternion in world), angular velocity [rad/s] and
        specific force [m/s^2] (both in imu_link), the orientation perturbed by a random rotation of sigma
        per axis."""
        c = self.config
        if c.gyro_bias_random_walk > 0.0:
            self.bias = self.bias + rng.normal(0.0, c.gyro_bias_random_walk / math.sqrt(c.rate), 3)
        perturbation = pin.exp3(rng.normal(0.0, c.orientation_sigma, 3))
        return ImuSample(
            orientation=matrix_to_quaternion(quaternion_to_matrix(orientation) @ perturbation),
            angular_velocity=angular_velocity + self.bias + rng.normal(0.0, c.gyro_sigma, 3),
            linear_acceleration=specific_force + rng.normal(0.0, c.accel_sigma, 3),
        )


def dvl_velocity(velocity: Array, altitude: float, config: Dvl, rng: np.random.Generator) -> Array | None:
    """Velocity over ground in the DVL frame [m/s] with noise, or None without bottom lock at this
    altitude [m]."""
    noise = rng.normal(0.0, config.velocity_sigma, 3)
    if not config.minimum_altitude <= altitude <= config.maximum_altitude:
        return None
    return velocity + noise
