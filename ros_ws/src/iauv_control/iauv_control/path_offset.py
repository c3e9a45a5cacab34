"""Beyond the paper: the vehicle's path moved sideways to pass the object at the arm's design distance. Pure.

The paper's vehicle follows a straight path past the object; the arm's reach window and its grasp
timing are laid out for the object `design` metres beside that path (0.45 m: config/control.yaml,
`arm.grasp_station`). An object 0.1 m nearer the path puts the hand closer to the vehicle's body: the
wrist bends to 2.8 rad, the manipulability falls from 0.004 to below 0.001 during the grasp, the palm
swings 2-5 cm around its reference and the grip slips in the lift (docs/results.md, "Harder
perception"). So, while the object is being tracked, the path is moved sideways by

    d = sign(e) * min(max(|e| - deadband, 0), limit),   e = (object - start) . n - design

(n the path's left normal), reached through a critically damped second-order filter with time
constant `time_constant` so that the reference's position and velocity stay continuous; from the grasp
on (the object is in the hand or about to be) the target no longer changes. The vehicle keeps its
speed along the path: only its lateral position changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PathOffsetSettings:
    design: float  # [m] the object's distance beside the path the arm is laid out for (left: > 0)
    deadband: float  # [m] deviations up to this leave the path where it is
    limit: float  # [m] the largest sideways move; 0 disables it
    time_constant: float  # [s] of the critically damped filter towards the target


def target_offset(settings: PathOffsetSettings, lateral: float) -> float:
    """The sideways move [m] (along the path's left normal) for an object `lateral` [m] left of the path."""
    error = lateral - settings.design
    magnitude = min(max(abs(error) - settings.deadband, 0.0), settings.limit)
    return math.copysign(magnitude, error)


class PathOffset:
    """The path's sideways offset [m] and its rate [m/s], one control period at a time."""

    def __init__(self, settings: PathOffsetSettings, period: float) -> None:
        s = settings
        if min(s.deadband, s.limit) < 0.0 or not s.time_constant > 0.0 or not period > 0.0:
            raise ValueError("deadband and limit must be >= 0, the time constant and the period > 0")
        self.settings, self.period = settings, period
        self.target = 0.0
        self.offset = 0.0
        self.rate = 0.0

    def aim(self, start: Array, heading: float, object_position: Array) -> None:
        """A new estimate of the object's world position [m] for a path from `start` [m] at `heading` [rad]."""
        normal = np.array([-math.sin(heading), math.cos(heading)])
        lateral = float((np.asarray(object_position, float)[:2] - np.asarray(start, float)[:2]) @ normal)
        self.target = target_offset(self.settings, lateral)

    def step(self) -> tuple[float, float]:
        """Advance one period (semi-implicit Euler of x'' = w^2 (target - x) - 2 w x', w = 1 / tau)."""
        w = 1.0 / self.settings.time_constant
        acceleration = w * w * (self.target - self.offset) - 2.0 * w * self.rate
        self.rate += acceleration * self.period
        self.offset += self.rate * self.period
        return self.offset, self.rate
