"""iauv_control.thruster_allocation: eqs 33, 36, 37 on the configured thrusters."""

from __future__ import annotations

import numpy as np
import pytest

from tests.support.configuration import control

THRUSTERS = control().vehicle.thrusters


def test_allocation_inverts_the_configured_propeller_matrix() -> None:
    allocation = THRUSTERS.allocation()
    assert allocation.h @ allocation.pseudo_inverse == pytest.approx(np.eye(6), abs=1e-12)
    thrust, saturated = allocation.allocate(np.array([10.0, 0.0, 5.0, 0.0, -3.0, 1.0]))
    assert not saturated and allocation.wrench(thrust) == pytest.approx([10.0, 0.0, 5.0, 0.0, -3.0, 1.0])


def test_allocation_saturates_keeping_the_wrench_direction() -> None:
    allocation = THRUSTERS.allocation()
    wish = np.array([1000.0, 200.0, -500.0, 10.0, 80.0, -30.0])
    thrust, saturated = allocation.allocate(wish)
    assert saturated and np.max(np.abs(thrust)) == pytest.approx(THRUSTERS.max_thrust)
    produced = allocation.wrench(thrust)
    assert produced / np.linalg.norm(produced) == pytest.approx(wish / np.linalg.norm(wish))
