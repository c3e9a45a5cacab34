"""From a camera image to the object's pose in camera_optical: markers, POSIT, covariance. Pure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from iauv_perception.marker_detection import DetectedMarker, DetectorConfig, detect_markers
from iauv_perception.posit import PositError, posit

Array = NDArray[np.float64]

DEFAULT_DETECTOR = DetectorConfig()  # frozen dataclass: safe to share


@dataclass(frozen=True)
class MarkerModel:
    """The object's markers (config/object.yaml): names, hues and positions in the object frame."""

    names: list[str]
    hues: list[int]
    positions: Array  # (n, 3) [m]


@dataclass(frozen=True)
class PoseEstimate:
    rotation: Array  # object -> camera_optical
    translation: Array  # the object's origin in camera_optical [m]
    covariance: Array  # 6x6 over (x, y, z, rotation vector), camera_optical
    markers: list[str]
    iterations: int
    reprojection_rms: float  # [px]


def project(rotation: Array, translation: Array, points: Array, k: Array) -> Array:
    camera = points @ rotation.T + translation
    return np.column_stack(
        [k[0, 0] * camera[:, 0] / camera[:, 2] + k[0, 2], k[1, 1] * camera[:, 1] / camera[:, 2] + k[1, 2]]
    )


def pose_covariance(rotation: Array, translation: Array, points: Array, k: Array, pixel_sigma: float) -> Array:
    """sigma^2 (J^T J)^-1 of the reprojection over a perturbation (translation, rotation vector) of the pose."""
    base = project(rotation, translation, points, k).ravel()
    jacobian = np.zeros((base.size, 6))
    step = 1e-7
    for axis in range(6):
        delta = np.zeros(6)
        delta[axis] = step
        moved = project(pin.exp3(delta[3:]) @ rotation, translation + delta[:3], points, k).ravel()
        jacobian[:, axis] = (moved - base) / step
    return pixel_sigma**2 * np.linalg.pinv(jacobian.T @ jacobian)


def estimate_pose(
    rgb: NDArray[np.uint8],
    k: Array,
    markers: MarkerModel,
    detector: DetectorConfig = DEFAULT_DETECTOR,
    minimum_markers: int = 4,
    pixel_sigma_floor: float = 0.3,
) -> tuple[PoseEstimate | None, list[DetectedMarker], str]:
    """The pose of the object in the camera frame from one rgb8 image, or None with the reason.

    Args:
        rgb: the image; k: the 3x3 intrinsics of CameraInfo (ideal pinhole, no distortion).
        markers: the marker layout; detector: blob thresholds.
        minimum_markers: fewer found markers give no pose.
        pixel_sigma_floor: smallest image-point sigma used for the covariance [px].
    """
    found = detect_markers(rgb, markers.names, markers.hues, detector)
    if len(found) < minimum_markers:
        return None, found, f"{len(found)} markers found, {minimum_markers} needed"
    index = {name: i for i, name in enumerate(markers.names)}
    points = np.array([markers.positions[index[m.name]] for m in found])
    pixels = np.array([[m.u, m.v] for m in found])
    normalised = np.column_stack([(pixels[:, 0] - k[0, 2]) / k[0, 0], (pixels[:, 1] - k[1, 2]) / k[1, 1]])
    try:
        result = posit(points, normalised)
    except PositError as error:
        return None, found, str(error)
    origin = result.translation - result.rotation @ points[0]
    residual = project(result.rotation, origin, points, k) - pixels
    rms = float(np.sqrt(np.mean(np.sum(residual**2, axis=1))))
    sigma = max(rms, pixel_sigma_floor)
    covariance = pose_covariance(result.rotation, origin, points, k, sigma)
    return PoseEstimate(result.rotation, origin, covariance, [m.name for m in found], result.iterations, rms), found, ""
