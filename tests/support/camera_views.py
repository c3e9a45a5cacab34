"""Views of the object for the camera and perception tests and the perception benchmark: camera
placements looking at it, and the scene the simulator's renderer draws."""

from __future__ import annotations

import numpy as np
from iauv_common.object_model import ObjectModel

from iauv_sim.sensors.camera import Scene


def look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """camera_optical placement at `eye` [m]: z towards the target, x right, y down."""
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0.0, -1.0, 0.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, y, z])
    pose[:3, 3] = eye
    return pose


def scene(obj: ObjectModel, camera_pose: np.ndarray, object_pose: np.ndarray) -> Scene:
    """The object alone on a floor 3 cm below its centre, no fingers in view."""
    return Scene(camera_pose, -0.03, object_pose, obj.radius, 0.5 * obj.length, [], 0.005, 0.0075)


def camera_poses(
    rng: np.random.Generator,
    count: int,
    distances: tuple[float, float] = (0.25, 0.8),
    elevations: tuple[float, float] = (20.0, 80.0),
) -> list[np.ndarray]:
    """Views looking at the object from `distances` [m] and `elevations` [deg] above its horizontal
    plane; by default those of the tracking and positioning phases: 0.25-0.8 m away, from 20-80 degrees."""
    poses = []
    for _ in range(count):
        distance = rng.uniform(*distances)
        elevation, azimuth = np.radians(rng.uniform(*elevations)), rng.uniform(-np.pi, np.pi)
        eye = distance * np.array(
            [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)]
        )
        poses.append(look_at(eye, rng.normal(0.0, 0.01, 3)))
    return poses
