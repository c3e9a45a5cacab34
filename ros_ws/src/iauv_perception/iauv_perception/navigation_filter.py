"""Navigation: an error-state extended Kalman filter of the vehicle's pose and velocity. Pure.

Nominal state: position p and velocity v in world (ENU, z up), attitude q (base_link -> world), and the
accelerometer and gyro biases. Error state (15): [dp, dv, dtheta (local), db_a, db_g]. The IMU drives the
prediction (strapdown: v' = R (f - b_a) + g, q' = q (x) (w - b_g)); updates come from the IMU's own
orientation (sigma 0.1 deg), the DVL's velocity over ground in its frame, the pressure sensor's depth and
the GPS's horizontal position (Sola 2017, "Quaternion kinematics for the error-state Kalman filter").
Each update is gated: an innovation whose Mahalanobis distance exceeds the chi-square quantile is
rejected as an outlier and counted. A sensor whose `reopen_after`-th measurement in a row fails the
gate is no outlier: the filter is the one that is wrong (overconfident), so its covariance is scaled
up (by powers of two) until the innovation passes the gate, and the measurement is fused. Without
this, a filter with a tight sigma and no position fix could lock itself out of the DVL and
dead-reckon on the IMU alone. A sensor that falls silent just stops updating; the prediction
carries the estimate (DVL dead reckoning through GPS or pressure dropouts, and so on). A
non-finite input is refused, and a state that goes non-finite anyway is caught where it happens: the
filter goes back to its last finite state with its covariance inflated and counts the reset, so that
nothing non-finite ever leaves it.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]
GATE = {1: 10.83, 2: 13.82, 3: 16.27}  # chi-square 99.9% quantiles by degrees of freedom
STATE = ("position", "velocity", "rotation", "accel_bias", "gyro_bias", "covariance", "time")
STATE += ("angular_velocity", "previous_angular_velocity", "specific_force")
RESET_INFLATION = 4.0  # the covariance after a reset, times that of the last finite state
skew = pin.skew


@dataclass(frozen=True)
class FilterConfig:
    gravity: float  # [m/s^2]
    accel_noise: float  # accelerometer white noise sigma per sample [m/s^2]
    gyro_noise: float  # gyro white noise sigma per sample [rad/s]
    accel_bias_walk: float  # [m/s^2/sqrt(s)]
    gyro_bias_walk: float  # [rad/s/sqrt(s)]
    imu_rate: float  # [Hz], to turn per-sample sigmas into densities
    orientation_sigma: float  # [rad] of the IMU's orientation output
    dvl_sigma: float  # [m/s]
    depth_sigma: float  # [m]
    gps_sigma: float  # [m] horizontal, per axis
    dvl_position: Array  # DVL in base_link [m]
    pressure_position: Array  # pressure sensor in base_link [m]
    gps_position: Array  # GPS antenna in base_link [m]
    initial_position_sigma: float  # [m]
    initial_velocity_sigma: float  # [m/s]
    initial_bias_sigma: tuple[float, float] = (0.05, 0.005)  # accelerometer [m/s^2], gyro [rad/s]
    reopen_after: int = 5  # the n-th gate failure in a row of one sensor is fused anyway


@dataclass
class Rejections:
    orientation: int = 0
    dvl: int = 0
    depth: int = 0
    gps: int = 0


@dataclass
class NavigationFilter:
    config: FilterConfig
    position: Array = field(default_factory=lambda: np.zeros(3))
    velocity: Array = field(default_factory=lambda: np.zeros(3))
    rotation: Array = field(default_factory=lambda: np.eye(3))
    accel_bias: Array = field(default_factory=lambda: np.zeros(3))
    gyro_bias: Array = field(default_factory=lambda: np.zeros(3))
    covariance: Array = field(default_factory=lambda: np.eye(15))
    time: float | None = None
    angular_velocity: Array = field(default_factory=lambda: np.zeros(3))  # last bias-corrected gyro [rad/s]
    previous_angular_velocity: Array = field(default_factory=lambda: np.zeros(3))  # the one before [rad/s]
    specific_force: Array = field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))
    rejections: Rejections = field(default_factory=Rejections)
    consecutive: Rejections = field(default_factory=Rejections)  # rejections in a row, per sensor
    refused_inputs: int = 0  # non-finite measurements refused
    resets: int = 0  # non-finite states caught (back to the last finite one)
    _last_finite: dict[str, object] | None = None

    def __post_init__(self) -> None:
        c = self.config
        diagonal = np.concatenate(
            [
                [c.initial_position_sigma**2] * 3,
                [c.initial_velocity_sigma**2] * 3,
                [math.radians(5.0) ** 2] * 3,
                [c.initial_bias_sigma[0] ** 2] * 3,
                [c.initial_bias_sigma[1] ** 2] * 3,
            ]
        )
        self.covariance = np.diag(diagonal)
        self.specific_force = np.array([0.0, 0.0, c.gravity])

    # -- guarding against non-finite values --------------------------------------------------------
    def is_finite(self) -> bool:
        return all(np.all(np.isfinite(getattr(self, name))) for name in STATE if getattr(self, name) is not None)

    def guard(self) -> bool:
        """Keep the state when it is finite; otherwise go back to the last finite one (covariance
        inflated) and count a reset. Returns True when it reset."""
        if self.is_finite():
            self._last_finite = {name: copy.deepcopy(getattr(self, name)) for name in STATE}
            return False
        if self._last_finite is None:
            raise FloatingPointError("the navigation filter was never finite")
        for name, value in self._last_finite.items():
            setattr(self, name, copy.deepcopy(value))
        self.covariance = self.covariance * RESET_INFLATION
        self.resets += 1
        return True

    def _refuse(self, *values: object) -> bool:
        """Count and refuse a measurement with a non-finite value."""
        if all(v is None or np.all(np.isfinite(np.asarray(v, dtype=float))) for v in values):
            return False
        self.refused_inputs += 1
        return True

    # -- prediction ------------------------------------------------------------------------------
    def predict(self, time: float, specific_force: Array | None = None, angular_velocity: Array | None = None) -> None:
        """Propagate to `time` [s] with the IMU sample stamped `time`: the mean specific force [m/s^2] and
        angular rate [rad/s] in base_link over the sample period that ends at `time`, as a strapdown
        IMU's increments give them (docs/interfaces.md, imu/data). Without a sample, the last is held.
        The rotation is integrated exactly for a constant rate and the specific force is applied at the
        mid-interval attitude, so the prediction is exact for the sensor's own increments."""
        if self._refuse(specific_force, angular_velocity):
            specific_force = angular_velocity = None
        if specific_force is not None:
            self.specific_force = np.asarray(specific_force, dtype=float)
        if angular_velocity is not None:
            self.previous_angular_velocity = self.angular_velocity
            self.angular_velocity = np.asarray(angular_velocity, dtype=float) - self.gyro_bias
            if self.time is None:
                self.previous_angular_velocity = self.angular_velocity
        if self.time is None:
            self.time = time
            return
        dt = time - self.time
        if dt <= 0.0:
            return
        self.time = time
        c = self.config
        f = self.specific_force - self.accel_bias
        w = self.angular_velocity
        r = self.rotation
        step = pin.exp3(w * dt)
        acceleration = r @ pin.exp3(0.5 * w * dt) @ f + np.array([0.0, 0.0, -c.gravity])
        self.position = self.position + self.velocity * dt + 0.5 * acceleration * dt * dt
        self.velocity = self.velocity + acceleration * dt
        self.rotation = r @ step
        transition = np.eye(15)
        transition[0:3, 3:6] = np.eye(3) * dt
        transition[3:6, 6:9] = -r @ skew(f) * dt
        transition[3:6, 9:12] = -r * dt
        transition[6:9, 6:9] = step.T
        transition[6:9, 12:15] = -np.eye(3) * dt
        noise = np.zeros((15, 15))
        density_a = c.accel_noise**2 / c.imu_rate
        density_g = c.gyro_noise**2 / c.imu_rate
        noise[3:6, 3:6] = np.eye(3) * density_a * dt
        noise[6:9, 6:9] = np.eye(3) * density_g * dt
        noise[9:12, 9:12] = np.eye(3) * c.accel_bias_walk**2 * dt
        noise[12:15, 12:15] = np.eye(3) * c.gyro_bias_walk**2 * dt
        self.covariance = transition @ self.covariance @ transition.T + noise

    # -- updates ---------------------------------------------------------------------------------
    def _update(self, residual: Array, h: Array, variance: Array, kind: str) -> bool:
        if self._refuse(residual):
            return False
        s = h @ self.covariance @ h.T + variance
        distance = float(residual @ np.linalg.solve(s, residual))
        gate = GATE[len(residual)]
        if distance > gate:
            if getattr(self.consecutive, kind) + 1 < self.config.reopen_after:
                setattr(self.rejections, kind, getattr(self.rejections, kind) + 1)
                setattr(self.consecutive, kind, getattr(self.consecutive, kind) + 1)
                return False
            # the filter is overconfident: inflate its covariance until the innovation passes the gate
            projected = h @ self.covariance @ h.T
            factor = 1.0
            while distance > gate and factor < 1e12:
                factor *= 2.0
                s = factor * projected + variance
                distance = float(residual @ np.linalg.solve(s, residual))
            self.covariance = self.covariance * factor
        setattr(self.consecutive, kind, 0)
        gain = self.covariance @ h.T @ np.linalg.inv(s)
        correction = gain @ residual
        identity = np.eye(15)
        joseph = identity - gain @ h
        self.covariance = joseph @ self.covariance @ joseph.T + gain @ variance @ gain.T
        self.position = self.position + correction[0:3]
        self.velocity = self.velocity + correction[3:6]
        self.rotation = self.rotation @ pin.exp3(correction[6:9])
        self.accel_bias = self.accel_bias + correction[9:12]
        self.gyro_bias = self.gyro_bias + correction[12:15]
        return True

    def update_orientation(self, measured: Array) -> bool:
        """The IMU's orientation output (base_link -> world rotation matrix)."""
        h = np.zeros((3, 15))
        h[:, 6:9] = np.eye(3)
        residual = pin.log3(self.rotation.T @ measured)
        return self._update(residual, h, np.eye(3) * self.config.orientation_sigma**2, "orientation")

    def update_dvl(self, measured: Array) -> bool:
        """Velocity over ground at the DVL, in its frame (base_link axes) [m/s]. The lever-arm term needs
        the rate at the measurement's instant: the IMU gives the mean over its last period, so the rate
        is extrapolated half a period ahead from the last two samples, and the extrapolation's own
        error (half the change between them) is added to the measurement's variance."""
        c = self.config
        rate = self.angular_velocity + 0.5 * (self.angular_velocity - self.previous_angular_velocity)
        rate_sigma = max(
            c.gyro_noise, 0.5 * float(np.linalg.norm(self.angular_velocity - self.previous_angular_velocity))
        )
        body_velocity = self.rotation.T @ self.velocity
        predicted = body_velocity + np.cross(rate, c.dvl_position)
        h = np.zeros((3, 15))
        h[:, 3:6] = self.rotation.T
        h[:, 6:9] = skew(body_velocity)
        h[:, 12:15] = skew(c.dvl_position)
        variance = np.eye(3) * (c.dvl_sigma**2 + (rate_sigma * float(np.linalg.norm(c.dvl_position))) ** 2)
        return self._update(np.asarray(measured) - predicted, h, variance, "dvl")

    def update_height(self, sensor_height: float) -> bool:
        """World height of the pressure sensor, from its depth and the surface's height [m]."""
        c = self.config
        lever = self.rotation @ c.pressure_position
        h = np.zeros((1, 15))
        h[0, 2] = 1.0
        h[0, 6:9] = -(self.rotation @ skew(c.pressure_position))[2]
        residual = np.array([sensor_height - (self.position[2] + lever[2])])
        return self._update(residual, h, np.array([[c.depth_sigma**2]]), "depth")

    def update_gps(self, east: float, north: float) -> bool:
        """Horizontal position of the antenna in world [m]."""
        c = self.config
        lever = self.rotation @ c.gps_position
        h = np.zeros((2, 15))
        h[:, 0:2] = np.eye(2)
        h[:, 6:9] = -(self.rotation @ skew(c.gps_position))[:2]
        residual = np.array([east, north]) - (self.position[:2] + lever[:2])
        return self._update(residual, h, np.eye(2) * c.gps_sigma**2, "gps")

    def initialise_attitude(self, measured: Array) -> None:
        """Start from the IMU's orientation output (base_link -> world), with its sigma."""
        self.rotation = np.asarray(measured, dtype=float).copy()
        self.covariance[6:9, :] = 0.0
        self.covariance[:, 6:9] = 0.0
        self.covariance[6:9, 6:9] = np.eye(3) * self.config.orientation_sigma**2
