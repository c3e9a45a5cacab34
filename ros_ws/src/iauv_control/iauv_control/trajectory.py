"""Reference trajectories: the convex blend of eqs 21-23 and the vehicle's speed profile. Pure."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Array = NDArray[np.float64]


def blend(elapsed: float, duration: float) -> tuple[float, float]:
    """lambda(t) of eq 21 and its rate: from 1 to 0 with zero rate and acceleration at both ends
    (lambda = 1 - (10 s^3 - 15 s^4 + 6 s^5), s = t / T), so the trajectory is C2.

    Args:
        elapsed: time since the start of the motion [s]; duration: T [s].
    """
    if duration <= 0.0 or elapsed >= duration:
        return 0.0, 0.0
    s = max(elapsed, 0.0) / duration
    return 1.0 - (10 * s**3 - 15 * s**4 + 6 * s**5), -(30 * s**2 - 60 * s**3 + 30 * s**4) / duration


def carry(elapsed: float, duration: float) -> tuple[float, float]:
    """mu(t) = t (1 - s)^3: starts at 0 with unit rate and vanishes with zero rate at t = T; it carries
    the velocity a retarget started with, so that velocity stays continuous at the retarget."""
    if duration <= 0.0 or elapsed >= duration:
        return 0.0, 0.0
    t = max(elapsed, 0.0)
    s = t / duration
    return t * (1.0 - s) ** 3, (1.0 - s) ** 3 - 3.0 * s * (1.0 - s) ** 2


class PoseTrajectory:
    """A pose moving from where it is to a (possibly moving) goal, eqs 21-23.

    Position: x(t) = lambda x_i + (1 - lambda) x_d(t) (eq 21). Orientation: the axis-angle blend of eqs
    22-23 applied to the rotation from R_i to R_d, R(t) = R_i exp((1 - lambda) log(R_i^T R_d(t))) (with
    R_i = I this is eq 23 itself; relative to R_i the axis stays well defined). A moving goal x_d(t)
    keeps the trajectory continuous, as the paper notes. A retarget (a new goal, or a new duration)
    starts again from the current pose and carries the current velocity through mu(t) (see carry), so
    position and velocity are continuous across it.
    """

    def __init__(self, start: pin.SE3) -> None:
        self.start = start
        self.start_time = 0.0
        self.duration = 0.0
        self.start_velocity = np.zeros(6)  # [v in the reference frame, w in the start's frame]

    def retarget(self, now: float, duration: float, current: pin.SE3, current_velocity: Array) -> None:
        """Start a new motion at `now` [s] from `current` moving at `current_velocity` ([v; w] in the
        reference frame) that lasts `duration` [s]."""
        self.start = current
        self.start_time = now
        self.duration = duration
        velocity = np.asarray(current_velocity, dtype=float)
        self.start_velocity = np.concatenate([velocity[:3], current.rotation.T @ velocity[3:]])

    def sample(self, now: float, goal: pin.SE3, goal_velocity: Array) -> tuple[pin.SE3, Array]:
        """Pose and twist ([v; w], reference frame) at `now` towards `goal` moving at `goal_velocity`."""
        elapsed = now - self.start_time
        lam, lam_rate = blend(elapsed, self.duration)
        mu, mu_rate = carry(elapsed, self.duration)
        goal_velocity = np.asarray(goal_velocity, dtype=float)
        start = self.start
        position = lam * start.translation + (1.0 - lam) * goal.translation + mu * self.start_velocity[:3]
        velocity = (
            lam_rate * (start.translation - goal.translation)
            + (1.0 - lam) * goal_velocity[:3]
            + mu_rate * self.start_velocity[:3]
        )
        relative = pin.log3(start.rotation.T @ goal.rotation)
        tangent = (1.0 - lam) * relative + mu * self.start_velocity[3:]
        rotation = start.rotation @ pin.exp3(tangent)
        # Angular velocity: rate of the tangent through the right Jacobian of exp, in the reference frame.
        tangent_rate = -lam_rate * relative + mu_rate * self.start_velocity[3:]
        goal_rate_local = goal.rotation.T @ goal_velocity[3:]
        tangent_rate = tangent_rate + (1.0 - lam) * (pin.Jlog3(start.rotation.T @ goal.rotation) @ goal_rate_local)
        angular = rotation @ (pin.Jexp3(tangent) @ tangent_rate)
        return pin.SE3(rotation, position), np.concatenate([velocity, angular])


class SpeedProfile:
    """The vehicle's surge speed: from rest to cruise in `ramp` seconds with a trapezoidal acceleration
    (Table 8: "acceleration time 5 s, acceleration profile trapezoidal"), then constant; a stop ramps
    down the same way. Jerk phases last `jerk_fraction` of the ramp each.
    """

    def __init__(self, cruise: float, ramp: float, jerk_fraction: float = 0.2) -> None:
        if not cruise >= 0.0 or not ramp > 0.0 or not 0.0 < jerk_fraction <= 0.5:
            raise ValueError("cruise >= 0, ramp > 0 and 0 < jerk_fraction <= 0.5 are required")
        self.cruise, self.ramp, self.jerk_time = cruise, ramp, jerk_fraction * ramp
        self.peak_acceleration = cruise / (ramp - self.jerk_time)
        self.start_time: float | None = None
        self.stop_time: float | None = None
        self.stop_from = (0.0, 0.0)  # (distance, speed) when the stop began

    def _ramp(self, t: float) -> tuple[float, float, float]:
        """Distance, speed and acceleration of the ramp from rest to cruise, t since its start."""
        a, tj, ramp = self.peak_acceleration, self.jerk_time, self.ramp
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        jerk = a / tj
        if t < tj:
            return jerk * t**3 / 6.0, 0.5 * jerk * t**2, jerk * t
        d1, v1 = jerk * tj**3 / 6.0, 0.5 * jerk * tj**2
        if t < ramp - tj:
            dt = t - tj
            return d1 + v1 * dt + 0.5 * a * dt**2, v1 + a * dt, a
        d2, v2 = d1 + v1 * (ramp - 2 * tj) + 0.5 * a * (ramp - 2 * tj) ** 2, v1 + a * (ramp - 2 * tj)
        if t < ramp:
            dt = t - (ramp - tj)
            return d2 + v2 * dt + 0.5 * a * dt**2 - jerk * dt**3 / 6.0, v2 + a * dt - 0.5 * jerk * dt**2, a - jerk * dt
        d3 = d2 + v2 * tj + 0.5 * a * tj**2 - jerk * tj**3 / 6.0
        return d3 + self.cruise * (t - ramp), self.cruise, 0.0

    def start(self, now: float) -> None:
        if self.start_time is None:
            self.start_time = now

    def stop(self, now: float) -> None:
        """Decelerate to rest from `now` with the mirrored ramp (used by a safe abort)."""
        if self.stop_time is None and self.start_time is not None:
            distance, speed, _ = self.sample(now)
            self.stop_from = (distance, speed)
            self.stop_time = now

    def sample(self, now: float) -> tuple[float, float, float]:
        """Distance travelled [m], speed [m/s] and acceleration [m/s^2] at `now`."""
        if self.start_time is None:
            return 0.0, 0.0, 0.0
        if self.stop_time is None or self.cruise == 0.0:
            return self._ramp(now - self.start_time)
        # The stop is the ramp played backwards, scaled to the speed the stop began at.
        distance, speed = self.stop_from
        scale = speed / self.cruise
        remaining = self.ramp - min(now - self.stop_time, self.ramp)
        ramp_distance, ramp_speed, ramp_acceleration = self._ramp(remaining)
        full_distance = self._ramp(self.ramp)[0]
        return distance + scale * (full_distance - ramp_distance), scale * ramp_speed, -scale * ramp_acceleration
