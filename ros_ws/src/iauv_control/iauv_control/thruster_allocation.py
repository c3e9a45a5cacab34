"""Thruster allocation (eqs 33, 36, 37): tau = H S, S = H^+ u. Pure."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def propeller_matrix(positions: Array, directions: Array) -> Array:
    """H of eq 37: column i is [V_i; P_mi x V_i], mapping thrusts [N] to the body wrench [N, N m].

    Args:
        positions: (n, 3) thruster positions P_mi in the body frame [m].
        directions: (n, 3) thrust directions V_i (normalised here).
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    directions = np.asarray(directions, dtype=float).reshape(-1, 3)
    if positions.shape != directions.shape:
        raise ValueError("one direction per thruster position")
    directions = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    return np.vstack([directions.T, np.cross(positions, directions).T])


class ThrusterAllocation:
    """S = H^+ u (eq 33) with H square and invertible here (eq 37), then per-thruster saturation.

    When a thrust saturates the whole vector is scaled so that the largest one sits at the limit, which
    keeps the direction of the commanded wrench (rather than clipping thrusters independently).
    """

    def __init__(self, positions: Array, directions: Array, max_thrust: float) -> None:
        self.h = propeller_matrix(positions, directions)
        if self.h.shape[0] != 6:
            raise ValueError("the propeller matrix must have 6 rows")
        if np.linalg.matrix_rank(self.h) < 6:
            raise ValueError("the thruster layout cannot produce every wrench (H is rank deficient)")
        self.pseudo_inverse = np.linalg.pinv(self.h)
        if not max_thrust > 0.0:
            raise ValueError("max_thrust must be positive")
        self.max_thrust = max_thrust

    def allocate(self, wrench: Array) -> tuple[Array, bool]:
        """Thrusts [N] for the body wrench [N, N m]; True if they had to be scaled down."""
        thrust = self.pseudo_inverse @ np.asarray(wrench, dtype=float)
        peak = float(np.max(np.abs(thrust)))
        if peak > self.max_thrust:
            return thrust * (self.max_thrust / peak), True
        return thrust, False

    def wrench(self, thrust: Array) -> Array:
        """tau = H S (eq 36)."""
        return self.h @ thrust
