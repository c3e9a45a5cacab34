"""Sensor models of the I-AUV (paper, section "I-AUV model"): GPS, pressure, IMU, DVL.

Each function maps the true state to a measurement with the configured noise drawn from the one
seeded numpy Generator of the simulator. World is ENU (x east, z up); base_link is FLU. Pure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]

# WGS-84 (NIMA TR8350.2).
WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


def local_to_geodetic(
    east: float, north: float, up: float, latitude0: float, longitude0: float
) -> tuple[float, float, float]:
    """Latitude, longitude [deg] and altitude [m] of a point east/north/up [m] of a datum on the ellipsoid.

    Tangent-plane approximation with the meridian and prime-vertical radii of curvature at the datum
    (error below 1 mm within 1 km).
    """
    phi = math.radians(latitude0)
    s2 = math.sin(phi) ** 2
    meridian = WGS84_A * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * s2) ** 1.5
    prime_vertical = WGS84_A / math.sqrt(1.0 - WGS84_E2 * s2)
    latitude = latitude0 + math.degrees(north / meridian)
    longitude = longitude0 + math.degrees(east / (prime_vertical * math.cos(phi)))
    return latitude, longitude, up


@dataclass(frozen=True)
class GpsConfig:
    rate: float  # [Hz]
    horizontal_sigma: float  # [m] per axis
    vertical_sigma: float  # [m]
    datum_latitude: float  # [deg]
    datum_longitude: float  # [deg]
    lose_fix_underwater: bool
    fix_depth: float  # [m]


@dataclass(frozen=True)
class GpsFix:
    latitude: float  # [deg]
    longitude: float  # [deg]
    altitude: float  # [m] above the sea surface (negative under water)
    has_fix: bool
    covariance: Array  # 3x3 ENU [m^2]


def gps_fix(antenna: Array, surface_z: float, config: GpsConfig, rng: np.random.Generator) -> GpsFix:
    """A fix of the antenna at world position `antenna` [m]; the datum is the world origin's horizontal
    position on the sea surface (altitude 0)."""
    noise = rng.normal(0.0, 1.0, 3) * np.array(
        [config.horizontal_sigma, config.horizontal_sigma, config.vertical_sigma]
    )
    depth = surface_z - float(antenna[2])
    has_fix = not (config.lose_fix_underwater and depth > config.fix_depth)
    latitude, longitude, altitude = local_to_geodetic(
        float(antenna[0] + noise[0]),
        float(antenna[1] + noise[1]),
        float(antenna[2] - surface_z + noise[2]),
        config.datum_latitude,
        config.datum_longitude,
    )
    covariance = np.diag([config.horizontal_sigma**2, config.horizontal_sigma**2, config.vertical_sigma**2])
    return GpsFix(latitude, longitude, altitude, has_fix, covariance)


@dataclass(frozen=True)
class PressureConfig:
    rate: float  # [Hz]
    depth_sigma: float  # [m] of sea water
    atmospheric_pressure: float  # [Pa]


def absolute_pressure(
    depth: float, rho: float, gravity: float, config: PressureConfig, rng: np.random.Generator
) -> tuple[float, float]:
    """Absolute pressure [Pa] at `depth` [m] with noise equivalent to depth_sigma, and its variance [Pa^2]."""
    sigma = rho * gravity * config.depth_sigma
    return config.atmospheric_pressure + rho * gravity * depth + float(rng.normal(0.0, sigma)), sigma * sigma


@dataclass(frozen=True)
class ImuConfig:
    rate: float  # [Hz]
    orientation_sigma: float  # [rad] per axis
    gyro_noise_density: float  # [rad/s/sqrt(Hz)]
    accel_noise_density: float  # [m/s^2/sqrt(Hz)]
    gyro_bias: tuple[float, float, float]  # [rad/s]
    gyro_bias_random_walk: float  # [rad/s/sqrt(s)]

    @property
    def gyro_sigma(self) -> float:
        return self.gyro_noise_density * math.sqrt(self.rate)

    @property
    def accel_sigma(self) -> float:
        return self.accel_noise_density * math.sqrt(self.rate)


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


def quaternion_multiply(a: Array, b: Array) -> Array:
    """Hamilton product of quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def rotation_vector_to_quaternion(vector: Array) -> Array:
    angle = float(np.linalg.norm(vector))
    if angle < 1e-15:
        return np.array([0.5 * vector[0], 0.5 * vector[1], 0.5 * vector[2], 1.0])
    axis = vector / angle
    return np.concatenate([axis * math.sin(0.5 * angle), [math.cos(0.5 * angle)]])


class Imu:
    """The IMU with its optional gyro bias random walk (state kept between samples)."""

    def __init__(self, config: ImuConfig) -> None:
        self.config = config
        self.bias = np.asarray(config.gyro_bias, dtype=float).copy()

    def sample(
        self,
        orientation: Array,
        angular_velocity: Array,
        specific_force: Array,
        rng: np.random.Generator,
    ) -> ImuSample:
        """Measurements of the true orientation (quaternion in world), angular velocity and specific force
        (both in imu_link), with the orientation perturbed by a random rotation of sigma per axis."""
        c = self.config
        if c.gyro_bias_random_walk > 0.0:
            self.bias = self.bias + rng.normal(0.0, c.gyro_bias_random_walk / math.sqrt(c.rate), 3)
        perturbation = rotation_vector_to_quaternion(rng.normal(0.0, c.orientation_sigma, 3))
        measured = quaternion_multiply(orientation, perturbation)
        return ImuSample(
            orientation=measured / np.linalg.norm(measured),
            angular_velocity=angular_velocity + self.bias + rng.normal(0.0, c.gyro_sigma, 3),
            linear_acceleration=specific_force + rng.normal(0.0, c.accel_sigma, 3),
        )


@dataclass(frozen=True)
class DvlConfig:
    rate: float  # [Hz]
    velocity_sigma: float  # [m/s] per axis
    minimum_altitude: float  # [m]
    maximum_altitude: float  # [m]


def dvl_velocity(velocity: Array, altitude: float, config: DvlConfig, rng: np.random.Generator) -> Array | None:
    """Velocity over ground in the DVL frame [m/s] with noise, or None without bottom lock."""
    noise = rng.normal(0.0, config.velocity_sigma, 3)
    if not config.minimum_altitude <= altitude <= config.maximum_altitude:
        return None
    return velocity + noise


def parse_sensor_configs(sensors: dict[str, Any]) -> tuple[GpsConfig, PressureConfig, ImuConfig, DvlConfig]:
    """Check the `sensors` parameters of the GPS, pressure sensor, IMU and DVL."""
    gps, pressure, imu, dvl = sensors["gps"], sensors["pressure"], sensors["imu"], sensors["dvl"]
    for name in ("gps", "pressure", "imu", "dvl", "joint_states", "wrench", "camera"):
        if not float(sensors[name]["rate"]) > 0.0:
            raise ValueError(f"sensors.{name}.rate must be positive")
    for name, value in (
        ("gps.horizontal_sigma", gps["horizontal_sigma"]),
        ("gps.vertical_sigma", gps["vertical_sigma"]),
        ("pressure.depth_sigma", pressure["depth_sigma"]),
        ("imu.orientation_sigma", imu["orientation_sigma"]),
        ("imu.gyro_noise_density", imu["gyro_noise_density"]),
        ("imu.accel_noise_density", imu["accel_noise_density"]),
        ("imu.gyro_bias_random_walk", imu["gyro_bias_random_walk"]),
        ("dvl.velocity_sigma", dvl["velocity_sigma"]),
    ):
        if not float(value) >= 0.0:
            raise ValueError(f"sensors.{name} must be >= 0")
    if not -90.0 <= float(gps["datum_latitude"]) <= 90.0 or not -180.0 <= float(gps["datum_longitude"]) <= 180.0:
        raise ValueError("sensors.gps datum out of range")
    return (
        GpsConfig(
            float(gps["rate"]),
            float(gps["horizontal_sigma"]),
            float(gps["vertical_sigma"]),
            float(gps["datum_latitude"]),
            float(gps["datum_longitude"]),
            bool(gps["lose_fix_underwater"]),
            float(gps["fix_depth"]),
        ),
        PressureConfig(
            float(pressure["rate"]), float(pressure["depth_sigma"]), float(pressure["atmospheric_pressure"])
        ),
        ImuConfig(
            float(imu["rate"]),
            float(imu["orientation_sigma"]),
            float(imu["gyro_noise_density"]),
            float(imu["accel_noise_density"]),
            tuple(float(v) for v in imu["gyro_bias"]),
            float(imu["gyro_bias_random_walk"]),
        ),
        DvlConfig(
            float(dvl["rate"]),
            float(dvl["velocity_sigma"]),
            float(dvl["minimum_altitude"]),
            float(dvl["maximum_altitude"]),
        ),
    )
