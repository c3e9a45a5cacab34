"""The object's pose in world from the camera's estimates, for an object at rest on the floor. Pure.

Each estimate (the object in camera_optical at the image's tick, with POSIT's covariance) goes to world
through the navigation's vehicle pose and the arm's forward kinematics at that tick. The object does not
move until it is grasped, so the track is the covariance-weighted fusion of the estimates (a Kalman
filter on a constant with a little process noise): distant, uncertain estimates barely move it, close
ones dominate, and an estimate more than `gate` sigmas away is rejected as an outlier. Between images,
the object in the arm's frame follows from the vehicle's current pose estimate.

The world position of an estimate carries the navigation's error at its time, which is not white: many
distant estimates fused together make the track confident of a position that is off by the navigation's
drift, and a close, precise estimate then looks like an outlier. So after `restart_after` rejections in
a row the track restarts from the latest estimate (the estimates agree with each other, not with it).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from iauv_common.contract import Phase

GATE = 16.27  # chi-square 99.9% with 3 degrees of freedom
# From the grasp on the hand hides the object and holds it: its estimates no longer move the track.
FROZEN_PHASES = (Phase.GRASPING, Phase.LIFTING, Phase.COMPLETED)


class ObjectTrack:
    def __init__(self, position_drift: float, angle_drift: float, restart_after: int) -> None:
        """Args: position_drift [m/sqrt(s)], angle_drift [rad/sqrt(s)]: how fast the track may forget;
        restart_after: consecutive rejected estimates that restart the track."""
        self.position_drift = position_drift
        self.angle_drift = angle_drift
        self.restart_after = restart_after
        self.consecutive_rejections = 0
        self.pose: pin.SE3 | None = None
        self.position_covariance = np.eye(3)
        self.angle_covariance = np.eye(3)
        self.last_time: float | None = None
        self.accepted = 0
        self.rejected = 0
        self.restarts = 0

    def update(
        self, time: float, world_from_camera: pin.SE3, camera_from_object: pin.SE3, covariance: np.ndarray
    ) -> bool:
        """Fuse one estimate; `covariance` is POSIT's 6x6 over (position, rotation vector) in the camera frame.
        Returns False when the estimate is rejected."""
        measured = world_from_camera * camera_from_object
        rotation = world_from_camera.rotation
        position_noise = rotation @ covariance[:3, :3] @ rotation.T
        angle_noise = rotation @ covariance[3:, 3:] @ rotation.T
        if self.pose is None or self.consecutive_rejections >= self.restart_after:
            self.restarts += self.pose is not None
            self.consecutive_rejections = 0
            self.pose = measured
            self.position_covariance, self.angle_covariance = position_noise, angle_noise
            self.last_time = time
            self.accepted += 1
            return True
        dt = max(time - (self.last_time or time), 0.0)
        prior_p = self.position_covariance + np.eye(3) * self.position_drift**2 * dt
        prior_a = self.angle_covariance + np.eye(3) * self.angle_drift**2 * dt
        innovation = measured.translation - self.pose.translation
        s = prior_p + position_noise
        if float(innovation @ np.linalg.solve(s, innovation)) > GATE:
            self.rejected += 1
            self.consecutive_rejections += 1
            return False
        self.consecutive_rejections = 0
        gain = prior_p @ np.linalg.inv(s)
        translation = self.pose.translation + gain @ innovation
        self.position_covariance = (np.eye(3) - gain) @ prior_p
        angle_gain = prior_a @ np.linalg.inv(prior_a + angle_noise)
        turn = angle_gain @ pin.log3(measured.rotation @ self.pose.rotation.T)
        self.angle_covariance = (np.eye(3) - angle_gain) @ prior_a
        self.pose = pin.SE3(pin.exp3(turn) @ self.pose.rotation, translation)
        self.last_time = time
        self.accepted += 1
        return True

    def observe(
        self, time: float, phase: Phase, world_from_camera: pin.SE3, camera_from_object: pin.SE3, covariance: np.ndarray
    ) -> bool:
        """One frame's estimate, taken unless the phase freezes the track (FROZEN_PHASES). Returns whether
        it was fused."""
        return phase not in FROZEN_PHASES and self.update(time, world_from_camera, camera_from_object, covariance)

    def position_sigma(self) -> float:
        """Largest standard deviation of the tracked position [m]."""
        return float(np.sqrt(np.max(np.linalg.eigvalsh(self.position_covariance))))

    def in_frame(self, world_from_frame: pin.SE3) -> pin.SE3 | None:
        """The object's pose in a frame whose placement in world is given."""
        return None if self.pose is None else world_from_frame.actInv(self.pose)


def relative_twist_of_fixed_point(base_twist: np.ndarray, base_from_frame: pin.SE3, point: np.ndarray) -> np.ndarray:
    """[v; w] in `frame` axes of a world-fixed point at `point` (frame coordinates) as seen from a frame
    rigidly attached to the vehicle, whose body twist is base_twist = [v_b; w_b] (base_link)."""
    rotation = base_from_frame.rotation
    omega = rotation.T @ base_twist[3:]
    lever = base_from_frame.translation + rotation @ point
    velocity = rotation.T @ (base_twist[:3] + np.cross(base_twist[3:], lever))
    return -np.concatenate([velocity, omega])
