"""The virtual-force grasp planner reproduces Figures 24 (sphere) and 25 (cylinder)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_perception.grasp_planner import plan_grasp, quality, virtual_forces
from iauv_perception.surfaces import cylinder, sphere
from tests.support.configuration import planner

CYLINDER = cylinder(0.025, 0.06)  # Table 8
SPHERE = sphere(0.05)


def starts(radius_xy: float, heights: tuple[float, float, float], rng: np.random.Generator) -> list[np.ndarray]:
    """Random non-equilateral initial candidates on a surface of revolution."""
    result = []
    for _ in range(12):
        angles = np.sort(rng.uniform(0.0, 2 * math.pi, 3))
        gaps = np.diff(np.r_[angles, angles[0] + 2 * math.pi])
        if np.max(np.abs(gaps - 2 * math.pi / 3)) < 0.3:
            continue  # already nearly equilateral
        z = rng.uniform(*heights[:2], 3)
        result.append(np.column_stack([radius_xy * np.cos(angles), radius_xy * np.sin(angles), z]))
    return result


@pytest.mark.parametrize("surface", [CYLINDER, SPHERE], ids=["cylinder (Figure 25)", "sphere (Figure 24)"])
def test_non_equilateral_starts_reach_an_equilateral_grasp_through_the_centre_of_mass(surface) -> None:
    rng = np.random.default_rng(0)
    heights = (-0.02, 0.02, 0.0) if surface is CYLINDER else (-0.015, 0.015, 0.0)
    radius = 0.025 if surface is CYLINDER else 0.05
    config = planner()
    for initial in starts(radius, heights, rng):
        q1_start = quality(initial, np.zeros(3), np.array([0.0, 0.0, 1.0]))[0]
        plan = plan_grasp(surface, initial, config=config)
        assert plan.converged, plan
        assert plan.q1 < 0.02 and q1_start > plan.q1  # equilateral (Q1 = 0 for a regular polygon)
        assert plan.q3 < 1e-3  # the grasp plane through the centre of mass [m]
        assert np.all(plan.virtual_forces < config.threshold)


def test_contacts_end_on_the_surface_after_the_safety_distance() -> None:
    initial = np.array([[0.025, 0.0, 0.02], [0.0, 0.025, -0.01], [-0.025, 0.0, 0.005]])
    plan = plan_grasp(CYLINDER, initial, config=planner(safety_distance=0.01))
    assert np.allclose(np.hypot(plan.positions[:, 0], plan.positions[:, 1]), 0.025)


def test_the_equilateral_grasp_through_the_centre_is_an_equilibrium() -> None:
    angles = np.radians([0.0, 120.0, 240.0])
    normals = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)])
    forces = virtual_forces(0.025 * normals, normals, np.zeros(3), np.array([0.0, 0.0, 1.0]), planner())
    tangential = forces - np.sum(forces * normals, axis=1, keepdims=True) * normals
    assert np.abs(tangential).max() < 1e-12
    q1, q2, q3 = quality(0.025 * normals, np.zeros(3), np.array([0.0, 0.0, 1.0]))
    assert q1 == pytest.approx(0.0, abs=1e-12) and q3 == pytest.approx(0.0, abs=1e-12)
    assert q2 == pytest.approx(3 * math.sqrt(3) / 4 * 0.025**2)
