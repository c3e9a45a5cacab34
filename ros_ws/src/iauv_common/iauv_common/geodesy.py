"""Local east/north/up coordinates and geodetic ones around a datum (WGS-84, NIMA TR8350.2). Pure.

The contract's GPS (docs/interfaces.md, "gps/fix"): the datum is the world origin's horizontal
position on the sea surface; latitude and longitude come from the tangent plane with the meridian and
prime-vertical radii of curvature at the datum (error below 1 mm within 1 km); altitude is the
antenna's height above the sea surface (negative under water).
"""

from __future__ import annotations

import math

WGS84_A = 6378137.0  # semi-major axis [m]
WGS84_E2 = 6.69437999014e-3  # first eccentricity squared


def radii_of_curvature(latitude: float) -> tuple[float, float]:
    """Meridian and prime-vertical radii of curvature [m] at a latitude [deg]."""
    s2 = math.sin(math.radians(latitude)) ** 2
    return WGS84_A * (1.0 - WGS84_E2) / (1.0 - WGS84_E2 * s2) ** 1.5, WGS84_A / math.sqrt(1.0 - WGS84_E2 * s2)


def local_to_geodetic(east: float, north: float, latitude0: float, longitude0: float) -> tuple[float, float]:
    """Latitude and longitude [deg] of a point `east`, `north` [m] of the datum (latitude0, longitude0) [deg]."""
    meridian, prime_vertical = radii_of_curvature(latitude0)
    latitude = latitude0 + math.degrees(north / meridian)
    longitude = longitude0 + math.degrees(east / (prime_vertical * math.cos(math.radians(latitude0))))
    return latitude, longitude


def geodetic_to_local(latitude: float, longitude: float, latitude0: float, longitude0: float) -> tuple[float, float]:
    """East and north [m] of a point (latitude, longitude) [deg] from the datum (latitude0, longitude0) [deg]."""
    meridian, prime_vertical = radii_of_curvature(latitude0)
    return (
        math.radians(longitude - longitude0) * prime_vertical * math.cos(math.radians(latitude0)),
        math.radians(latitude - latitude0) * meridian,
    )
