"""The grasp planner's discretised surfaces (iauv_perception.surfaces): the paper's point counts, and
each point's nearest neighbours."""

from __future__ import annotations

import numpy as np
import pytest

from iauv_perception.surfaces import DISTANCE_ROWS, NEIGHBOURS, Surface, cylinder, sphere

CYLINDER = cylinder(0.025, 0.06)  # Table 8
SPHERE = sphere(0.05)


def test_the_surfaces_have_the_papers_point_counts() -> None:
    assert len(CYLINDER.points) == 1325 and len(SPHERE.points) == 1091
    assert np.allclose(np.linalg.norm(CYLINDER.normals, axis=1), 1.0)
    assert np.allclose(np.linalg.norm(SPHERE.points, axis=1), 0.05)


@pytest.mark.parametrize("surface", [CYLINDER, SPHERE, cylinder(0.05, 0.3, around=9, along=3, per_cap=5)])
def test_the_neighbours_are_those_of_the_whole_distance_matrix_sorted_at_once(surface: Surface) -> None:
    """Row blocks give the very neighbours, ties included, of the matrix computed whole."""
    points = surface.points
    assert len(points) % DISTANCE_ROWS  # a last block shorter than the others
    whole = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    np.fill_diagonal(whole, np.inf)
    assert np.array_equal(surface.neighbours, np.argsort(whole, axis=1)[:, :NEIGHBOURS])


def test_each_points_neighbours_are_the_nearest_other_points() -> None:
    points = CYLINDER.points
    for index in (0, 700, len(points) - 1):
        distances = np.linalg.norm(points - points[index], axis=1)
        chosen = distances[CYLINDER.neighbours[index]]
        assert index not in CYLINDER.neighbours[index]
        assert np.all(np.diff(chosen) >= 0.0)  # nearest first
        others = np.delete(distances, np.r_[index, CYLINDER.neighbours[index]])
        assert chosen.max() <= others.min()
