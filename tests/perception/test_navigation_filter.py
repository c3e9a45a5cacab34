"""The navigation filter on synthetic trajectories: strapdown prediction, the DVL's lever arm, the
gates, dropouts and noise consistency."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from iauv_perception.navigation_filter import FilterConfig, NavigationFilter
from iauv_sim.sensors.measurements import ImuKinematics, strapdown_means

G = 9.81
DVL = np.array([0.0, 0.0, -0.2])
PRESSURE = np.array([-0.35, 0.0, 0.0])
GPS = np.array([-0.3, 0.0, 0.3])


def config(**overrides: float) -> FilterConfig:
    values = dict(
        gravity=G,
        accel_noise=5.886e-3,
        gyro_noise=1.2217e-3,
        accel_bias_walk=1e-4,
        gyro_bias_walk=1e-5,
        imu_rate=100.0,
        orientation_sigma=math.radians(0.1),
        dvl_sigma=0.001,
        depth_sigma=0.3,
        gps_sigma=1.2,
        dvl_position=DVL,
        pressure_position=PRESSURE,
        gps_position=GPS,
        initial_position_sigma=0.05,
        initial_velocity_sigma=0.05,
    )
    values.update(overrides)
    return FilterConfig(**values)


class Motion:
    """A vehicle rocking in all three axes at a few rad/s^2 (as the arm's reactions rock it) while it
    accelerates along x: rotation R(t) = exp(a sin(w t)) about a fixed axis and a smooth position."""

    def __init__(self) -> None:
        self.axis = np.array([0.3, 0.8, 0.2]) / np.linalg.norm([0.3, 0.8, 0.2])

    def rotation(self, t: float) -> np.ndarray:
        return pin.exp3(self.axis * 0.15 * math.sin(2.0 * t))

    def position(self, t: float) -> np.ndarray:
        return np.array([0.05 * t**2, 0.1 * math.sin(0.5 * t), -0.02 * t])

    def velocity(self, t: float) -> np.ndarray:
        return np.array([0.1 * t, 0.05 * math.cos(0.5 * t), -0.02])

    def rate(self, t: float) -> np.ndarray:
        """Body angular velocity [rad/s] (the rotation is about a fixed axis)."""
        return self.axis * 0.3 * math.cos(2.0 * t)

    def kinematics(self, t: float) -> ImuKinematics:
        return ImuKinematics(t, self.rotation(t), self.velocity(t))


def run(
    filter_: NavigationFilter,
    motion: Motion,
    seconds: float,
    rng: np.random.Generator | None = None,
    dropout: tuple[float, float] = (-1.0, -1.0),
) -> list[float]:
    """IMU at 100 Hz (strapdown increments, noise if rng), DVL (silent during `dropout` [s]), pressure
    and GPS at 10 Hz; returns the position errors after each second."""
    c = filter_.config
    filter_.initialise_attitude(motion.rotation(0.0))
    filter_.predict(0.0, np.array([0.0, 0.0, G]), motion.rate(0.0))
    previous = motion.kinematics(0.0)
    errors = []
    for k in range(1, int(seconds * 100) + 1):
        t = k * 0.01
        now = motion.kinematics(t)
        rate, force = strapdown_means(previous, now, G)
        previous = now
        rotation = motion.rotation(t)
        measured_rotation = rotation
        if rng is not None:
            rate = rate + rng.normal(0.0, c.gyro_noise, 3)
            force = force + rng.normal(0.0, c.accel_noise, 3)
            measured_rotation = rotation @ pin.exp3(rng.normal(0.0, c.orientation_sigma, 3))
        filter_.predict(t, force, rate)
        if k % 10 == 0:
            body = rotation.T @ motion.velocity(t) + np.cross(motion.rate(t), DVL)
            if not dropout[0] <= t < dropout[1]:
                filter_.update_dvl(body + (rng.normal(0.0, c.dvl_sigma, 3) if rng is not None else 0.0))
            height = motion.position(t)[2] + (rotation @ PRESSURE)[2]
            filter_.update_height(height + (rng.normal(0.0, c.depth_sigma) if rng is not None else 0.0))
            antenna = motion.position(t) + rotation @ GPS
            noise = rng.normal(0.0, c.gps_sigma, 2) if rng is not None else np.zeros(2)
            filter_.update_gps(antenna[0] + noise[0], antenna[1] + noise[1])
        filter_.update_orientation(measured_rotation)
        if k % 100 == 0:
            errors.append(float(np.linalg.norm(filter_.position - motion.position(t))))
    return errors


def test_noiseless_strapdown_increments_keep_the_estimate_on_the_truth() -> None:
    motion = Motion()
    f = NavigationFilter(
        config(
            accel_noise=1e-4, gyro_noise=1e-5, orientation_sigma=1e-5, dvl_sigma=1e-4, depth_sigma=1e-3, gps_sigma=0.01
        )
    )
    errors = run(f, motion, 20.0)
    assert max(errors) < 2e-3
    assert np.linalg.norm(f.velocity - motion.velocity(20.0)) < 2e-3
    assert np.linalg.norm(pin.log3(f.rotation.T @ motion.rotation(20.0))) < 1e-4
    assert f.rejections.dvl == 0 and f.rejections.orientation == 0


def test_with_the_papers_sensor_noise_the_estimate_stays_within_a_few_centimetres() -> None:
    motion = Motion()
    f = NavigationFilter(config())
    errors = run(f, motion, 60.0, rng=np.random.default_rng(3))
    assert np.sqrt(np.mean(np.square(errors))) < 0.06  # the DVL keeps it smooth, the GPS (1.2 m) bounds the drift
    assert np.linalg.norm(f.velocity - motion.velocity(60.0)) < 0.01
    sigma = np.sqrt(np.diag(f.covariance)[:3])
    assert np.all(np.abs(f.position - motion.position(60.0)) < 4.0 * sigma)  # consistent


def test_dead_reckoning_through_a_dvl_dropout_drifts_slowly_and_recovers() -> None:
    motion = Motion()
    f = NavigationFilter(config())
    errors = run(f, motion, 30.0, rng=np.random.default_rng(5), dropout=(10.0, 15.0))
    assert max(errors[10:15]) < 0.3
    assert errors[-1] < 0.15


def test_an_outlier_is_gated_and_counted() -> None:
    motion = Motion()
    f = NavigationFilter(config())
    run(f, motion, 5.0, rng=np.random.default_rng(7))
    before = f.position.copy()
    assert not f.update_gps(float(f.position[0]) + 50.0, float(f.position[1]))
    assert f.rejections.gps == 1
    np.testing.assert_allclose(f.position, before)


def test_a_sensor_that_keeps_failing_the_gate_is_fused_on_its_fifth_sample() -> None:
    """An overconfident filter (velocity 2 cm/s off with a sigma of 0.1 mm/s) must not lock the DVL
    out: four rejections, then the DVL is believed and the velocity comes back."""
    f = NavigationFilter(config(reopen_after=5))
    f.initialise_attitude(np.eye(3))
    f.predict(0.0, np.array([0.0, 0.0, G]), np.zeros(3))
    f.velocity = np.array([0.02, 0.0, 0.0])
    f.covariance = np.eye(15) * 1e-12  # converged everywhere, and wrongly sure of its velocity
    f.covariance[3:6, 3:6] = np.eye(3) * 1e-8
    accepted = [f.update_dvl(np.zeros(3)) for _ in range(6)]
    assert accepted == [False, False, False, False, True, True]
    assert f.rejections.dvl == 4 and f.consecutive.dvl == 0
    assert np.linalg.norm(f.velocity) < 2e-3


def test_the_dvl_lever_arm_is_taken_at_the_measurement_instant() -> None:
    """While the vehicle's pitch rate changes fast, the DVL 0.2 m under the CG sees omega x r; the
    filter's prediction of it must use the rate at that instant, not the IMU's mean of the last period."""
    motion = Motion()
    f = NavigationFilter(
        config(
            accel_noise=1e-4, gyro_noise=1e-5, orientation_sigma=1e-5, dvl_sigma=1e-4, depth_sigma=1e-3, gps_sigma=0.01
        )
    )
    run(f, motion, 10.0)
    assert f.rejections.dvl == 0


def test_non_finite_inputs_are_refused_and_a_non_finite_state_is_set_back_to_the_last_finite_one() -> None:
    f = NavigationFilter(config())
    f.initialise_attitude(np.eye(3))
    f.predict(0.0, np.array([0.0, 0.0, G]), np.zeros(3))
    f.predict(0.01, np.array([0.0, 0.0, G]), np.zeros(3))
    assert not f.guard()
    before = f.position.copy()
    f.predict(0.02, np.array([float("nan"), 0.0, G]), np.zeros(3))  # a sample with NaN: refused, last one held
    assert not f.update_dvl(np.array([float("inf"), 0.0, 0.0]))
    assert f.refused_inputs == 2 and f.is_finite()
    assert not f.guard()
    f.velocity[0] = float("nan")  # whatever made it so, nothing non-finite leaves the filter
    assert f.guard() and f.resets == 1
    assert f.is_finite() and np.allclose(f.position, before, atol=1e-3)
