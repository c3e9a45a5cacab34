"""iauv_control.grasp_targets: fingertip and palm poses from a grasp plan."""

from __future__ import annotations

import numpy as np
import pytest

from iauv_control.grasp_targets import grasp_geometry, turn_about_z, turn_for_palm
from tests.support.configuration import robot_model


def test_grasp_geometry_of_an_equilateral_cylinder_grasp() -> None:
    robot = robot_model()
    angles = np.radians([10.0, 130.0, 250.0])
    normals = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(3)])
    positions = 0.025 * normals
    geometry = grasp_geometry(positions, normals, robot.fingertip_radius, robot.fingers)
    palm = geometry.palm
    assert palm.rotation[:, 0] == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)  # the hand points down the axis
    assert palm.translation[:2] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert palm.translation[2] > 0.03  # above the top of the 6 cm cylinder
    for tip, normal in zip(geometry.fingertips, normals[[0, 2, 1]], strict=True):
        assert tip.rotation[:, 0] == pytest.approx(-normal, abs=1e-12)  # approach into the object
    turned = turn_about_z(geometry, 0.4)
    assert turn_for_palm(geometry, turned.palm) == pytest.approx(0.4)
