"""POSIT against exact data and against OpenCV's solvePnP (ITERATIVE) with noise."""

from __future__ import annotations

import cv2
import numpy as np
import pinocchio as pin
import pytest

from iauv_perception.posit import PositError, posit
from tests.support.configuration import object_model

MARKERS = object_model().markers
K = np.array([[457.0, 0.0, 319.5], [0.0, 457.0, 239.5], [0.0, 0.0, 1.0]])


def random_pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A pose in the camera's working range: 0.3-1.5 m away, in view, seen from above the object's top."""
    distance = rng.uniform(0.3, 1.5)
    # the camera looks at the object from a direction within 60 deg of its axis
    tilt, azimuth = rng.uniform(0.0, np.radians(60.0)), rng.uniform(0.0, 2 * np.pi)
    view = np.array([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)])
    z = -view  # camera z towards the object
    x = np.cross(z, [0.0, 0.0, 1.0] if abs(z[2]) < 0.99 else [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    roll = pin.exp3(z * rng.uniform(-np.pi, np.pi))
    camera_in_object = roll @ np.column_stack([x, np.cross(z, x), z])
    offset = rng.uniform(-0.15, 0.15, 2) * distance  # not always centred
    camera_position = distance * view + camera_in_object[:, 0] * offset[0] + camera_in_object[:, 1] * offset[1]
    rotation = camera_in_object.T
    return rotation, -rotation @ camera_position


def visible(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    camera_in_object = -rotation.T @ translation
    return np.array(
        [n @ (camera_in_object - p) > 0.0 for p, n in zip(MARKERS.position_array, MARKERS.normal_array, strict=True)]
    )


def images(rotation: np.ndarray, translation: np.ndarray, points: np.ndarray) -> np.ndarray:
    camera = points @ rotation.T + translation
    return np.column_stack(
        [K[0, 0] * camera[:, 0] / camera[:, 2] + K[0, 2], K[1, 1] * camera[:, 1] / camera[:, 2] + K[1, 2]]
    )


def normalise(pixels: np.ndarray) -> np.ndarray:
    return np.column_stack([(pixels[:, 0] - K[0, 2]) / K[0, 0], (pixels[:, 1] - K[1, 2]) / K[1, 1]])


def errors(rotation, translation, true_rotation, true_translation) -> tuple[float, float]:
    return float(np.linalg.norm(translation - true_translation)), float(
        np.linalg.norm(pin.log3(rotation @ true_rotation.T))
    )


def test_exact_correspondences_give_the_pose_to_1e6() -> None:
    rng = np.random.default_rng(0)
    for _ in range(200):
        rotation, translation = random_pose(rng)
        points = MARKERS.position_array[visible(rotation, translation)]
        if len(points) < 4:
            continue
        result = posit(points, normalise(images(rotation, translation, points)))
        origin = result.translation - result.rotation @ points[0]
        position_error, angle_error = errors(result.rotation, origin, rotation, translation)
        assert result.converged
        assert position_error < 1e-6 and angle_error < 1e-6


def test_coplanar_or_too_few_points_fail_clearly() -> None:
    top = MARKERS.position_array[:4]  # the four markers on the top face
    with pytest.raises(PositError, match="coplanar"):
        posit(top, np.zeros((4, 2)) + [[0.0, 0.0], [0.1, 0.0], [0.0, 0.1], [0.1, 0.1]])
    with pytest.raises(PositError, match="at least 4"):
        posit(MARKERS.position_array[:3], np.zeros((3, 2)))


def test_with_half_a_pixel_of_noise_posit_is_within_1_2x_of_solvepnp() -> None:
    """solvePnP's ITERATIVE method starts from a DLT that needs six points, so the poses with at least six
    visible markers are compared."""
    rng = np.random.default_rng(1)
    posit_errors, pnp_errors = [], []
    while len(posit_errors) < 1000:
        rotation, translation = random_pose(rng)
        points = MARKERS.position_array[visible(rotation, translation)]
        if len(points) < 6:
            continue
        pixels = images(rotation, translation, points) + rng.normal(0.0, 0.5, (len(points), 2))
        result = posit(points, normalise(pixels))
        origin = result.translation - result.rotation @ points[0]
        posit_errors.append(errors(result.rotation, origin, rotation, translation))
        ok, rvec, tvec = cv2.solvePnP(points, pixels, K, None, flags=cv2.SOLVEPNP_ITERATIVE)
        assert ok
        pnp_errors.append(errors(cv2.Rodrigues(rvec)[0], tvec.ravel(), rotation, translation))
    posit_median, pnp_median = np.median(posit_errors, axis=0), np.median(pnp_errors, axis=0)
    print(
        f"median position error: POSIT {posit_median[0] * 1e3:.2f} mm, solvePnP {pnp_median[0] * 1e3:.2f} mm; "
        f"median angle error: POSIT {np.degrees(posit_median[1]):.3f} deg, solvePnP {np.degrees(pnp_median[1]):.3f} deg"
    )
    assert posit_median[0] <= 1.2 * pnp_median[0]
    assert posit_median[1] <= 1.2 * pnp_median[1]
