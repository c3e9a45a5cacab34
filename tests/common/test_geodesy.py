"""iauv_common.geodesy: the contract's GPS conversion (docs/interfaces.md, "gps/fix")."""

from __future__ import annotations

import math

import pytest
from iauv_common.geodesy import geodetic_to_local, local_to_geodetic


def test_geodetic_conversion_uses_the_local_radii_of_curvature() -> None:
    latitude, _ = local_to_geodetic(0.0, 1000.0, 44.0, 9.0)
    # One minute of latitude is about 1852 m; at 44 deg the meridian radius is 6367.9 km.
    assert (latitude - 44.0) * 60.0 == pytest.approx(1000.0 / 1852.0, rel=5e-3)
    _, longitude = local_to_geodetic(1000.0, 0.0, 44.0, 9.0)
    assert (longitude - 9.0) == pytest.approx(
        math.degrees(1000.0 / (6388838.0 * math.cos(math.radians(44.0)))), rel=1e-4
    )


@pytest.mark.parametrize(("east", "north"), [(0.0, 0.0), (12.5, -3.0), (-800.0, 950.0)])
def test_local_and_geodetic_round_trip_to_a_millimetre(east: float, north: float) -> None:
    latitude, longitude = local_to_geodetic(east, north, 44.095, 9.86)
    assert geodetic_to_local(latitude, longitude, 44.095, 9.86) == pytest.approx((east, north), abs=1e-3)
