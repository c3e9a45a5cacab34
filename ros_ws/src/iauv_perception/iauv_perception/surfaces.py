"""Discretised object surfaces for the grasp planner: points and outward normals, object frame
(origin at the centre of mass, z the axis of symmetry). Pure.

The paper used 1091 points for the sphere and 1325 for the cylinder. Both grids here contain the
configurations the planner converges to: rings whose point counts are multiples of three (so three
points 120 deg apart exist) and, for the cylinder, a ring level with the centre of mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


NEIGHBOURS = 16
# Rows of the distance matrix computed at a time by Surface.build: 64 x 1325 x 3 differences are 2 MB,
# where the whole matrix at once took 42 MB (and its pages, faulted in afresh, a third of the time).
DISTANCE_ROWS = 64


@dataclass(frozen=True)
class Surface:
    name: str
    points: Array  # (n, 3) [m]
    normals: Array  # (n, 3) unit, outward
    spacing: float  # typical distance between neighbouring points [m]
    neighbours: NDArray[np.int64] = field(default_factory=lambda: np.zeros((0, NEIGHBOURS), dtype=np.int64))

    @staticmethod
    def build(name: str, points: Array, normals: Array, spacing: float) -> Surface:
        """The surface with the NEIGHBOURS nearest points of each point, for the planner's steps: each
        row of the distance matrix (the point itself at infinity) sorted, DISTANCE_ROWS rows at a time
        (the same distances and the same sort of each row as for the whole matrix at once)."""
        neighbours = np.empty((len(points), NEIGHBOURS), dtype=np.int64)
        for start in range(0, len(points), DISTANCE_ROWS):
            rows = points[start : start + DISTANCE_ROWS]
            distances = np.linalg.norm(rows[:, None, :] - points[None, :, :], axis=2)
            distances[np.arange(len(rows)), np.arange(start, start + len(rows))] = np.inf
            neighbours[start : start + len(rows)] = np.argsort(distances, axis=1)[:, :NEIGHBOURS]
        return Surface(name, points, normals, spacing, neighbours)


def cylinder(radius: float, length: float, around: int = 45, along: int = 25, per_cap: int = 100) -> Surface:
    """Lateral grid of `around` x `along` points (rings at both rims and level with the centre when
    `along` is odd) and two caps of `per_cap` points on a sunflower spiral: 1325 points by default."""
    if around % 3 or along < 2 or per_cap < 1 or radius <= 0.0 or length <= 0.0:
        raise ValueError("a cylinder needs around divisible by 3, along >= 2, per_cap >= 1 and positive size")
    angles = 2.0 * math.pi * np.arange(around) / around
    heights = np.linspace(-0.5 * length, 0.5 * length, along)
    aa, hh = np.meshgrid(angles, heights)
    lateral_normals = np.column_stack([np.cos(aa).ravel(), np.sin(aa).ravel(), np.zeros(aa.size)])
    lateral = np.column_stack([radius * lateral_normals[:, :2], hh.ravel()])
    k = np.arange(per_cap)
    rho = radius * np.sqrt((k + 0.5) / per_cap)
    phi = k * GOLDEN_ANGLE
    disk = np.column_stack([rho * np.cos(phi), rho * np.sin(phi)])
    caps, cap_normals = [], []
    for side in (1.0, -1.0):
        caps.append(np.column_stack([disk, np.full(per_cap, side * 0.5 * length)]))
        cap_normals.append(np.tile([0.0, 0.0, side], (per_cap, 1)))
    spacing = min(2.0 * math.pi * radius / around, length / (along - 1))
    return Surface.build("cylinder", np.vstack([lateral, *caps]), np.vstack([lateral_normals, *cap_normals]), spacing)


def sphere(radius: float, points: int = 1091) -> Surface:
    """Two poles and rings of latitude, each ring a multiple of three points, about evenly spread:
    1091 points by default (the equator included)."""
    if (points - 2) % 3 or points < 8 or radius <= 0.0:
        raise ValueError("a sphere needs 3 k + 2 points (k >= 2) and a positive radius")
    rings = max(1, int(round(math.sqrt(math.pi * points / 4.0))))
    if rings % 2 == 0:
        rings += 1  # an odd number of rings puts one on the equator
    latitudes = np.linspace(-math.pi / 2, math.pi / 2, rings + 2)[1:-1]
    weights = np.cos(latitudes)
    budget = (points - 2) // 3
    counts = np.maximum(1, np.floor(budget * weights / weights.sum())).astype(int)
    while counts.sum() < budget:
        counts[np.argmax(budget * weights / weights.sum() - counts)] += 1
    while counts.sum() > budget:
        counts[np.argmax(counts - budget * weights / weights.sum())] -= 1
    normals = [np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])]
    for latitude, count in zip(latitudes, 3 * counts, strict=True):
        angles = 2.0 * math.pi * np.arange(count) / count
        normals += list(
            np.column_stack(
                [
                    math.cos(latitude) * np.cos(angles),
                    math.cos(latitude) * np.sin(angles),
                    np.full(count, math.sin(latitude)),
                ]
            )
        )
    normals_array = np.array(normals)
    spacing = math.pi * radius / (rings + 1)
    return Surface.build("sphere", radius * normals_array, normals_array, spacing)
