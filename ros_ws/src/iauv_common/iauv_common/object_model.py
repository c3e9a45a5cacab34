"""The object to grasp and its visual markers (config/object.yaml, Table 8): its schema and the values
derived from it. Pure. The simulator builds the object from it; perception knows it from it."""

from __future__ import annotations

import math
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import model_validator

from iauv_common.validation import Schema, field

Array = NDArray[np.float64]


class MarkerLayout(Schema):
    """Coloured disks at known points of the object frame (origin at the centre of mass, z its axis)."""

    names: list[str] = field("marker identities", min_length=4)
    positions: list[float] = field("centres, flattened [x, y, z] triples, object frame", "m")
    normals: list[float] = field("outward unit surface normals at the centres, flattened triples")
    hues: list[int] = field("OpenCV hue of each marker (0-179)")
    radius: float = field("disk radius", "m", gt=0.0)

    @model_validator(mode="after")
    def _one_entry_per_marker(self) -> MarkerLayout:
        count = len(self.names)
        if len(self.positions) != 3 * count or len(self.normals) != 3 * count or len(self.hues) != count:
            raise ValueError("names, positions (3 values each), normals (3 each) and hues need one entry per marker")
        if any(not 0 <= h < 180 for h in self.hues):
            raise ValueError("hues are OpenCV hues, 0 to 179")
        return self

    @cached_property
    def position_array(self) -> Array:
        return np.asarray(self.positions, dtype=float).reshape(-1, 3)

    @cached_property
    def normal_array(self) -> Array:
        return np.asarray(self.normals, dtype=float).reshape(-1, 3)


class ObjectModel(Schema):
    shape: Literal["cylinder", "sphere"] = field("the object's shape (the simulator's contact model: cylinder)")
    radius: float = field("radius (Table 8)", "m", gt=0.0)
    length: float = field("length along its axis (Table 8; 0 for a sphere)", "m", ge=0.0)
    density: float = field("density (Table 8)", "kg/m^3", gt=0.0)
    mass: float = field("mass, checked against density x volume (Table 8)", "kg", gt=0.0)
    markers: MarkerLayout

    @model_validator(mode="after")
    def _mass_is_density_times_volume(self) -> ObjectModel:
        expected = self.density * self.volume
        if not math.isclose(self.mass, expected, rel_tol=1e-3):
            raise ValueError(f"mass {self.mass} kg does not match density x volume = {expected:.4f} kg")
        return self

    @property
    def volume(self) -> float:
        """[m^3]."""
        if self.shape == "sphere":
            return 4.0 / 3.0 * math.pi * self.radius**3
        return math.pi * self.radius**2 * self.length

    @property
    def inertia(self) -> Array:
        """Principal inertia about the centre of mass, axis z [kg m^2]: a solid cylinder or sphere."""
        if self.shape == "sphere":
            return np.full(3, 0.4 * self.mass * self.radius**2)
        axial = 0.5 * self.mass * self.radius**2
        transverse = self.mass * (3.0 * self.radius**2 + self.length**2) / 12.0
        return np.array([transverse, transverse, axial])
