"""The object's pose in world from the camera's estimates, for an object at rest on the floor. Pure.

Each estimate (the object in camera_optical, at the image's tick) goes to world through the navigation's
vehicle pose and the arm's forward kinematics at that tick, and is blended into the track with a first-
order filter of time constant `smoothing` (the object does not move until it is grasped, so averaging
beats the estimates' noise). Between images, the object in the arm's frame follows from the vehicle's
current pose estimate.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


class ObjectTrack:
    def __init__(self, smoothing: float) -> None:
        if not smoothing >= 0.0:
            raise ValueError("smoothing must be >= 0")
        self.smoothing = smoothing
        self.pose: pin.SE3 | None = None
        self.last_time: float | None = None
        self.estimates = 0

    def update(self, time: float, world_from_camera: pin.SE3, camera_from_object: pin.SE3) -> None:
        measured = world_from_camera * camera_from_object
        if self.pose is None or self.last_time is None:
            self.pose = measured
        else:
            dt = max(time - self.last_time, 0.0)
            weight = dt / (self.smoothing + dt) if self.smoothing > 0.0 else 1.0
            translation = self.pose.translation + weight * (measured.translation - self.pose.translation)
            rotation = self.pose.rotation @ pin.exp3(weight * pin.log3(self.pose.rotation.T @ measured.rotation))
            self.pose = pin.SE3(rotation, translation)
        self.last_time = time
        self.estimates += 1

    def seen_since(self, time: float) -> bool:
        return self.last_time is not None and self.last_time >= time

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
