"""The scenario of a simulation: initial state of vehicle, arm and object, environment, and solver.

Pure: turns the validated `physics` and `scenario` parameters (config/scenario.yaml) and the object
into the model's options and initial state; no rclpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from iauv_common.object_model import ObjectModel
from numpy.typing import NDArray

from iauv_sim.config import Physics
from iauv_sim.config import Scenario as ScenarioConfig
from iauv_sim.physics.model import IAUVModel, PhysicsOptions, RigidBodyState

Array = NDArray[np.float64]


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


def build_scenario(scenario: ScenarioConfig, physics: Physics, obj: ObjectModel) -> Scenario:
    """The Scenario of the parameters: the object stands upright on the floor, and the floor is where
    the object's base rests."""
    centre = np.array([scenario.object_position[0], scenario.object_position[1], -scenario.object_depth])
    floor_z = float(centre[2] - 0.5 * obj.length)
    if not floor_z < 0.0:
        raise ValueError("scenario.object_depth must put the sea floor below the vehicle's initial CG")
    options = PhysicsOptions(
        floor_z=floor_z,
        current=tuple(scenario.current),
        current_amplitude=tuple(scenario.current_amplitude),
        current_period=scenario.current_period,
        gravity=physics.gravity,
        buoyancy=physics.buoyancy,
        hydrodynamics=physics.hydrodynamics,
        added_mass=physics.added_mass,
        contacts=physics.contacts,
        object_enabled=True,
        scheme=physics.scheme,
        step=physics.step,
    )
    return Scenario(
        initial_depth=scenario.initial_depth,
        arm_rest=np.asarray(scenario.arm_rest, dtype=float),
        fingers_rest=np.asarray(scenario.fingers_rest, dtype=float),
        object_position=centre,
        object_yaw=scenario.object_yaw,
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
