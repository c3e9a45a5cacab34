"""SISO PID controllers (eqs 32 and 35) with anti-windup and derivative on the measured rate. Pure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass
class PidGains:
    kp: Array  # proportional
    ki: Array  # integral
    kd: Array  # derivative
    output_limit: Array  # |u| <= output_limit (np.inf for none)
    integral_limit: Array  # |ki * integral| <= integral_limit (anti-windup clamp)


class VectorPid:
    """Independent PIDs on each component of an error vector.

    u = Kp e + Kd de/dt + Ki int e (eq 35, eq 32), with de/dt supplied by the caller (the rate error,
    from measured velocities, rather than a differentiated position error). Anti-windup: the integral
    is clamped so that Ki int e stays within integral_limit, and it does not grow while the output
    saturates in the direction of the error (conditional integration).
    """

    def __init__(self, gains: PidGains) -> None:
        self.gains = gains
        self.integral = np.zeros_like(np.asarray(gains.kp, dtype=float))

    def reset(self) -> None:
        self.integral[:] = 0.0

    def update(self, error: Array, error_rate: Array, dt: float) -> Array:
        g = self.gains
        unsaturated = g.kp * error + g.kd * error_rate + g.ki * self.integral
        saturated = np.clip(unsaturated, -g.output_limit, g.output_limit)
        winding = (unsaturated != saturated) & (np.sign(error) == np.sign(unsaturated))
        candidate = self.integral + np.where(winding, 0.0, error * dt)
        with np.errstate(divide="ignore", invalid="ignore"):
            bound = np.where(g.ki > 0.0, g.integral_limit / g.ki, 0.0)
        self.integral = np.clip(candidate, -bound, bound)
        return np.clip(g.kp * error + g.kd * error_rate + g.ki * self.integral, -g.output_limit, g.output_limit)
