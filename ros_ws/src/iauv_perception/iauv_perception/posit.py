"""POSIT: Pose from Orthography and Scaling with ITerations (DeMenthon & Davis 1995, "Model-based object
pose in 25 lines of code"; the paper's section "Pose estimation algorithm", Figure 19). Pure.

Object points M_i (object frame, M_0 the reference point) and their images m_i in normalised camera
coordinates (x = (u - c_x) / f, y = (v - c_y) / f). POS: with the scaled-orthographic correction
eps_i, solve A I = x_i (1 + eps_i) - x_0 and A J = y_i (1 + eps_i) - y_0 for I = s i and J = s j, where
A = [M_i - M_0] and s = f / Z_0; then k = i x j and eps_i = (M_i - M_0) . k / Z_0. IT: repeat POS with
the new eps_i until they stop changing. At least four non-coplanar points are needed: A must have rank
3, and coplanar or too few points give a clear failure instead of a pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


class PositError(ValueError):
    """The points cannot give a pose (too few, coplanar, or behind the camera)."""


@dataclass(frozen=True)
class PositResult:
    rotation: Array  # object -> camera rotation (rows i, j, k)
    translation: Array  # M_0 in the camera frame [m]
    iterations: int
    converged: bool


def _nearest_rotation(matrix: Array) -> Array:
    u, _, vt = np.linalg.svd(matrix)
    rotation = u @ vt
    if np.linalg.det(rotation) < 0.0:
        u[:, -1] *= -1.0
        rotation = u @ vt
    return rotation


def posit(
    object_points: Array,
    image_points: Array,
    tolerance: float = 1e-12,
    max_iterations: int = 100,
    coplanarity_threshold: float = 1e-3,
) -> PositResult:
    """Pose of the object in the camera frame.

    Args:
        object_points: (n, 3) points in the object frame [m]; the first is M_0.
        image_points: (n, 2) their images in normalised camera coordinates [-].
        tolerance: stop when the largest change of eps_i is below this [-].
        max_iterations: iteration cap.
        coplanarity_threshold: smallest/largest singular value of A below which the points are coplanar.
    """
    points = np.asarray(object_points, dtype=float)
    images = np.asarray(image_points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or images.shape != (points.shape[0], 2):
        raise PositError("object points (n, 3) and image points (n, 2) of the same n are needed")
    if points.shape[0] < 4:
        raise PositError(f"POSIT needs at least 4 points, got {points.shape[0]}")
    a = points[1:] - points[0]
    singular = np.linalg.svd(a, compute_uv=False)
    if singular[-1] < coplanarity_threshold * singular[0]:
        raise PositError("the object points are coplanar (or collinear): POSIT needs non-coplanar points")
    b = np.linalg.pinv(a)
    eps = np.zeros(points.shape[0] - 1)
    x0, y0 = images[0]
    converged = False
    iterations = 0
    rotation = np.eye(3)
    z0 = 1.0
    for iterations in range(1, max_iterations + 1):  # noqa: B007
        big_i = b @ (images[1:, 0] * (1.0 + eps) - x0)
        big_j = b @ (images[1:, 1] * (1.0 + eps) - y0)
        norm_i, norm_j = np.linalg.norm(big_i), np.linalg.norm(big_j)
        if norm_i < 1e-15 or norm_j < 1e-15:
            raise PositError("degenerate image points")
        scale = np.sqrt(norm_i * norm_j)
        i, j = big_i / norm_i, big_j / norm_j
        k = np.cross(i, j)
        k /= np.linalg.norm(k)
        z0 = 1.0 / scale
        new_eps = a @ k / z0
        change = float(np.max(np.abs(new_eps - eps)))
        eps = new_eps
        rotation = np.vstack([i, np.cross(k, i), k])
        if change < tolerance:
            converged = True
            break
    rotation = _nearest_rotation(rotation)
    translation = np.array([x0 * z0, y0 * z0, z0])
    if z0 <= 0.0:
        raise PositError("the object would be behind the camera")
    return PositResult(rotation, translation, iterations, converged)
