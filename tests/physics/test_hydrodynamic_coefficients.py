"""Added mass of an ellipsoid from Lamb's integrals (iauv_sim.physics.hydrodynamic_coefficients)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from iauv_sim.physics.hydrodynamic_coefficients import ellipsoid_added_mass, ellipsoid_shape_factors

VEHICLE = (0.4, 0.3, 0.2)  # [m] the semi-axes of Table 1's 0.8 x 0.6 x 0.4 m vehicle
RHO = 1025.0  # [kg/m^3]


def lamb_integral(a: float, b: float, c: float, s: float) -> float:
    """a b c int_0^inf dl / ((s^2 + l) Delta(l)), by quadrature."""

    def delta(lam: float) -> float:
        return math.sqrt((a * a + lam) * (b * b + lam) * (c * c + lam))

    return a * b * c * quad(lambda lam: 1.0 / ((s * s + lam) * delta(lam)), 0.0, math.inf, limit=200)[0]


@pytest.mark.parametrize("axes", [VEHICLE, (1.0, 0.5, 0.25), (0.03, 0.2, 0.07)])
def test_the_factors_are_lambs_integrals_and_sum_to_two(axes: tuple[float, float, float]) -> None:
    factors = ellipsoid_shape_factors(*axes)
    assert factors == pytest.approx([lamb_integral(*axes, s) for s in axes], rel=1e-9)
    assert sum(factors) == pytest.approx(2.0, rel=1e-12)


def test_a_sphere_carries_half_its_displaced_mass_along_every_axis() -> None:
    assert ellipsoid_shape_factors(0.1, 0.1, 0.1) == pytest.approx([2.0 / 3.0] * 3, rel=1e-12)
    displaced = RHO * 4.0 / 3.0 * math.pi * 0.1**3
    a, b, c = 0.1, 0.1 * (1 + 1e-4), 0.1 * (1 - 1e-4)  # the rotational terms need distinct axes
    added = ellipsoid_added_mass(a, b, c, RHO)
    assert added[:3] == pytest.approx([displaced / 2.0] * 3, rel=1e-3)
    assert np.all(np.abs(added[3:]) < 1e-6 * displaced * 0.1**2)  # a sphere turns no water


def test_a_prolate_spheroid_has_lambs_closed_form() -> None:
    """Lamb (1932) / Fossen (1994): a > b = c, eccentricity e = sqrt(1 - (b/a)^2)."""
    a, b = 0.5, 0.2
    e = math.sqrt(1.0 - (b / a) ** 2)
    log = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * log - e)
    beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e**3) * log
    assert ellipsoid_shape_factors(a, b, b) == pytest.approx([alpha0, beta0, beta0], rel=1e-12)


def test_the_longest_axis_carries_the_least_added_mass() -> None:
    added = ellipsoid_added_mass(*VEHICLE, RHO)
    assert 0.0 < added[0] < added[1] < added[2]
    assert np.all(added[3:] > 0.0)
