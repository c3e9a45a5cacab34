"""iauv_control.vehicle_control: restoring forces (eq 34) and the ENU/FLU to NED/FRD conversion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_control.vehicle_control import RestoringForces, VehicleState


def test_restoring_forces_of_a_level_vehicle_with_excess_buoyancy() -> None:
    restoring = RestoringForces(981.0, 990.81, np.zeros(3), np.array([0.0, 0.0, -0.02]))
    g = restoring.g(np.zeros(3))
    assert g[:3] == pytest.approx([0.0, 0.0, 9.81])  # buoyant: (W - B) < 0, so g(eta) points down in FRD
    pitched = restoring.g(np.array([0.0, 0.2, 0.0]))
    assert pitched[4] == pytest.approx(0.02 * 990.81 * math.sin(0.2))  # -z_b B sin(theta): righting moment


def test_vehicle_state_converts_enu_flu_to_ned_frd() -> None:
    yaw = 0.3  # ENU yaw to the left = NED yaw to the right, negative
    state = VehicleState(
        np.array([1.0, 2.0, -3.0]),
        np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]),
        np.array([0.5, 0.1, 0.2]),
        np.array([0.0, 0.0, 0.4]),
    )
    eta, nu = state.ned()
    assert eta == pytest.approx([1.0, -2.0, 3.0, 0.0, 0.0, -yaw])
    assert nu == pytest.approx([0.5, -0.1, -0.2, 0.0, 0.0, -0.4])
