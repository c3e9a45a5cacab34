"""Beyond the paper: the palm's measured position error integrated into the CLIK's goal. Pure.

The CLIK (eqs 30-31) integrates joint references from the references themselves, so the joint PIDs'
lag (eq 32) never reaches it: the links' drag and added mass, the arm's weight in water changing with
the configuration and the object in the hand leave the palm about 1 cm from its reference while the hand
follows the object past the vehicle at 0.25 m/s, and 10 cm below it during the lift. A hand closed 1 cm
off the object's axis (40% of its radius) grips it with contact normals up to 30 degrees from the
equal spacing; the fingers' pushes then load their friction with 5-6 N of tangential force before the
lift begins (docs/results.md, "The lift"). The correction

    c = K_i * integral of (p_r - p) dt,   |c| <= limit

moves the CLIK's goal by c [m], so that the measured palm p converges on its reference p_r with the
time constant 1/K_i; with K_i well below the joint loops' bandwidth the outer loop stays stable. p_r is
the palm of the joint references less the correction they carry, so that the CLIK's own error towards
its goal (its business, eq 30) is not integrated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PalmCorrectionGains:
    integral_gain: float  # K_i [1/s]; 0 disables the correction
    limit: float  # the largest correction [m]


class PalmCorrection:
    """The bounded integral of the palm's position error, in arm_base axes."""

    def __init__(self, gains: PalmCorrectionGains, period: float) -> None:
        if gains.integral_gain < 0.0 or gains.limit < 0.0 or not period > 0.0:
            raise ValueError("the integral gain and the limit must be >= 0, the period > 0")
        self.gains, self.period = gains, period
        self.offset = np.zeros(3)

    def reset(self) -> None:
        self.offset = np.zeros(3)

    def update(self, reference: Array, measured: Array) -> Array:
        """The correction [m] after one period, from the palm's reference and measured positions [m]
        (arm_base); the integral stops at the limit (anti-windup by clamping its norm)."""
        step = self.gains.integral_gain * self.period * (np.asarray(reference, float) - np.asarray(measured, float))
        offset = self.offset + step
        norm = float(np.linalg.norm(offset))
        if norm > self.gains.limit:
            offset *= self.gains.limit / norm
        self.offset = offset
        return self.offset.copy()
