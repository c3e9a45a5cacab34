"""The scenario of a simulation: initial state of vehicle, arm and object, environment, and solver.

Pure: reads the nested `physics` and `scenario` parameters (config/scenario.yaml) and the robot
parameters; no rclpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from iauv_sim.physics.model import IAUVModel, ObjectDescription, PhysicsOptions, RigidBodyState

Array = NDArray[np.float64]
SCHEMES = ("dormand_prince5", "rk4", "heun2", "euler")


@dataclass(frozen=True)
class Scenario:
    """Initial conditions and environment, in world (z up, origin at the vehicle's initial CG)."""

    initial_depth: float  # depth of the vehicle's CG below the surface at t = 0 [m]
    arm_rest: Array  # [rad] 7
    fingers_rest: Array  # [rad] 6
    object_position: Array  # centre of the object in world [m]
    object_yaw: float  # [rad]
    floor_z: float  # sea floor height in world [m]
    physics: PhysicsOptions

    @property
    def surface_z(self) -> float:
        """Height of the sea surface in world [m]."""
        return self.initial_depth

    def depth_of(self, z: float) -> float:
        """Depth below the surface of a point at world height z [m]."""
        return self.initial_depth - z


def _vector(value: Any, size: int, name: str) -> Array:
    array = np.asarray(value, dtype=float)
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be {size} finite numbers, got {value!r}")
    return array


def parse_scenario(scenario: dict[str, Any], physics: dict[str, Any], obj: ObjectDescription) -> Scenario:
    """Check the `scenario` and `physics` parameters and build the Scenario.

    The object stands upright on the floor; the floor is where the object's base rests.
    """
    scheme = str(physics["scheme"])
    if scheme not in SCHEMES:
        raise ValueError(f"physics.scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}")
    step = float(physics["step"])
    if not 0.0 < step <= 0.01:
        raise ValueError(f"physics.step must be in (0, 0.01] s, got {step}")
    initial_depth = float(scenario["initial_depth"])
    if not initial_depth > 0.0:
        raise ValueError("scenario.initial_depth must be positive (the vehicle starts under water)")
    object_depth = float(scenario["object_depth"])
    xy = _vector(scenario["object_position"], 2, "scenario.object_position")
    centre = np.array([xy[0], xy[1], -object_depth])
    floor_z = centre[2] - 0.5 * obj.length
    if not floor_z < 0.0:
        raise ValueError("scenario.object_depth must put the sea floor below the vehicle's initial CG")
    period = float(scenario["current_period"])
    if period < 0.0:
        raise ValueError("scenario.current_period must be >= 0")
    options = PhysicsOptions(
        floor_z=floor_z,
        current=tuple(_vector(scenario["current"], 3, "scenario.current")),
        current_amplitude=tuple(_vector(scenario["current_amplitude"], 3, "scenario.current_amplitude")),
        current_period=period,
        gravity=bool(physics["gravity"]),
        buoyancy=bool(physics["buoyancy"]),
        hydrodynamics=bool(physics["hydrodynamics"]),
        added_mass=bool(physics["added_mass"]),
        contacts=bool(physics["contacts"]),
        object_enabled=True,
        scheme=scheme,
        step=step,
    )
    return Scenario(
        initial_depth=initial_depth,
        arm_rest=_vector(scenario["arm_rest"], 7, "scenario.arm_rest"),
        fingers_rest=_vector(scenario["fingers_rest"], 6, "scenario.fingers_rest"),
        object_position=centre,
        object_yaw=float(scenario["object_yaw"]),
        floor_z=floor_z,
        physics=options,
    )


def place_initial_state(model: IAUVModel, scenario: Scenario) -> None:
    """Vehicle at rest at the origin heading east, arm and fingers at rest, object standing on the floor.

    The object starts 1 mm into the floor's spring (its static sinkage is 0.8 mm) so that it does not
    drop onto the floor at t = 0.
    """
    zero = np.zeros(3)
    vehicle = RigidBodyState(zero.copy(), np.array([0.0, 0.0, 0.0, 1.0]), zero.copy(), zero.copy())
    half_yaw = 0.5 * scenario.object_yaw
    settled = scenario.object_position - np.array([0.0, 0.0, 0.001])
    obj = RigidBodyState(
        settled, np.array([0.0, 0.0, math.sin(half_yaw), math.cos(half_yaw)]), zero.copy(), zero.copy()
    )
    model.set_state(vehicle, np.concatenate([scenario.arm_rest, scenario.fingers_rest]), np.zeros(13), obj)
