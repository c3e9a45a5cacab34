"""The I-AUV multibody model: a typed facade over the compiled core (iauv_sim.physics._core).

It turns the robot and object parameters (config/iauv.yaml, iauv_common's config/object.yaml) and the
physics options of a scenario into the core's parameters, checks the derived coefficients against
their formulas, and exposes the state, the commands and everything that sensors and ground truth need.
A model error (scenario.model_error) makes the simulated robot differ from its description, which is
what the stack is told on robot_description. No rclpy.

Conventions: world is z up (REP-103); the vehicle's and the object's twists are in their own body
frames (FLU), linear part first; quaternions are (x, y, z, w).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from iauv_common.contract import ACTUATED_JOINTS, DISTAL_FRAMES, FINGERTIP_FRAMES
from iauv_common.object_model import ObjectModel
from numpy.typing import NDArray

from iauv_sim.config import ModelError, Robot
from iauv_sim.description.urdf_builder import RobotDescription, build_robot_description
from iauv_sim.physics import _core
from iauv_sim.physics import hydrodynamic_coefficients as coefficients

Array = NDArray[np.float64]
ContactKind = _core.ContactKind


@dataclass(frozen=True)
class PhysicsOptions:
    """Environment and solver settings of a simulation (scenario file, `physics`)."""

    floor_z: float = -0.63  # sea floor height in world [m]
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)  # ocean current in world [m/s]
    current_amplitude: tuple[float, float, float] = (0.0, 0.0, 0.0)  # sinusoidal part [m/s]
    current_period: float = 0.0  # [s]; 0 for a constant current
    gravity: bool = True
    buoyancy: bool = True
    hydrodynamics: bool = True
    added_mass: bool = True
    contacts: bool = True
    object_enabled: bool = True
    scheme: str = "dormand_prince5"  # Table 7: ode5 (Dormand-Prince)
    step: float = 1e-4  # Table 7 [s]


@dataclass(frozen=True)
class RigidBodyState:
    """Pose in world and twist in the body frame."""

    position: Array
    orientation: Array  # quaternion (x, y, z, w)
    linear_velocity: Array  # body frame [m/s]
    angular_velocity: Array  # body frame [rad/s]


@dataclass(frozen=True)
class Contact:
    """One active contact (paper eqs 11-20); vectors in world, forces on body a."""

    kind: ContactKind
    body_a: str
    body_b: str
    point_a: Array
    point_b: Array
    normal: Array
    penetration: float
    normal_force: float
    tangential_force: Array
    force: Array
    sliding_velocity: Array


def _close(name: str, actual: list[float], expected: Array, rel: float = 1e-5) -> None:
    actual = np.asarray(actual, dtype=float)
    if actual.shape != expected.shape or not np.allclose(actual, expected, rtol=rel, atol=1e-12):
        raise ValueError(
            f"{name} in config/iauv.yaml does not match its derivation: expected "
            f"[{', '.join(f'{v:.7g}' for v in np.ravel(expected))}], got {np.ravel(actual).tolist()}"
        )


def cylinder_geometry(robot: Robot) -> dict[str, tuple[float, float]]:
    """(radius, length) of each cylindrical body kind, from the robot parameters."""
    arm, gripper = robot.arm, robot.gripper
    return {
        "arm_link": (arm.link_radius, arm.link_length),
        "housing": (arm.housing_radius, arm.housing_length),
        "tube": (arm.tube_outer_radius, arm.dh_d[6]),
        "hand": (gripper.hand_radius, gripper.hand_length),
        "phalanx": (gripper.phalanx_radius, gripper.phalanx_length),
    }


def check_hydrodynamic_coefficients(robot: Robot) -> None:
    """Recompute every derived coefficient of config/iauv.yaml from its formula; raise if one differs."""
    rho = robot.water_density
    vehicle = robot.vehicle
    length, breadth, height, mass = vehicle.length, vehicle.breadth, vehicle.height, vehicle.mass
    _close(
        "robot.vehicle.inertia",
        vehicle.inertia,
        mass / 12.0 * np.array([breadth**2 + height**2, length**2 + height**2, length**2 + breadth**2]),
    )
    _close(
        "robot.vehicle.added_mass",
        vehicle.added_mass,
        coefficients.ellipsoid_added_mass(length / 2, breadth / 2, height / 2, rho),
    )
    quadratic = coefficients.box_quadratic_damping(length, breadth, height, rho, *vehicle.drag_coefficients)
    _close("robot.vehicle.quadratic_damping", vehicle.quadratic_damping, quadratic)
    _close(
        "robot.vehicle.linear_damping",
        vehicle.linear_damping,
        coefficients.linearised_damping(quadratic, vehicle.reference_speed),
    )
    hydro = robot.hydrodynamics
    reference = hydro.reference_speed
    for kind, (radius, body_length) in cylinder_geometry(robot).items():
        block = getattr(hydro, kind)
        _close(
            f"robot.hydrodynamics.{kind}.added_mass",
            block.added_mass,
            coefficients.cylinder_added_mass(radius, body_length, rho),
        )
        quadratic = coefficients.cylinder_quadratic_damping(
            radius, body_length, rho, hydro.cross_flow_drag_coefficient, hydro.axial_drag_coefficient
        )
        _close(f"robot.hydrodynamics.{kind}.quadratic_damping", block.quadratic_damping, quadratic)
        roll = coefficients.cylinder_roll_skin_friction(radius, body_length, rho, reference)
        _close(
            f"robot.hydrodynamics.{kind}.linear_damping",
            block.linear_damping,
            coefficients.linearised_damping(quadratic, reference, roll),
        )


def with_model_error(robot: Robot, error: ModelError) -> Robot:
    """The robot as simulated when it is not its model: masses and inertias times error.mass (the
    displaced volumes, hence the buoyancy, unchanged), damping times error.damping, added masses times
    error.added_mass."""
    if error.mass == error.damping == error.added_mass == 1.0:
        return robot
    m, d, a = error.mass, error.damping, error.added_mass
    tree = robot.model_dump()
    vehicle, arm, gripper = tree["vehicle"], tree["arm"], tree["gripper"]
    vehicle["mass"] *= m
    vehicle["buoyancy_ratio"] /= m  # the same volume displaces the same water
    vehicle["inertia"] = [v * m for v in vehicle["inertia"]]
    arm["link_mass"] *= m
    arm["link_inertia"] = [v * m for v in arm["link_inertia"]]
    arm["housing_mass"] *= m
    arm["tube_density"] *= m
    for key in ("hand", "phalanx"):
        gripper[f"{key}_mass"] *= m
        gripper[f"{key}_inertia"] = [v * m for v in gripper[f"{key}_inertia"]]
    blocks = [vehicle, *(tree["hydrodynamics"][k] for k in cylinder_geometry(robot))]
    for block in blocks:
        block["linear_damping"] = [v * d for v in block["linear_damping"]]
        block["quadratic_damping"] = [v * d for v in block["quadratic_damping"]]
        block["added_mass"] = [v * a for v in block["added_mass"]]
    return Robot.model_validate(tree)


def _coefficients_of(robot: Robot, kind: str) -> object:
    return robot.vehicle if kind == "vehicle" else getattr(robot.hydrodynamics, kind)


def build_core_parameters(
    robot: Robot, obj: ObjectModel, options: PhysicsOptions, description: RobotDescription
) -> _core.ModelParameters:
    """The compiled core's parameters from the robot and object descriptions and the physics options."""
    parameters = _core.ModelParameters()
    parameters.urdf = description.urdf
    manipulator = len(description.hydro_bodies) > 1
    parameters.actuated_joints = list(ACTUATED_JOINTS) if manipulator else []
    parameters.fingertip_frames = list(DISTAL_FRAMES) if manipulator else []
    parameters.fingertip_sensor_frames = list(FINGERTIP_FRAMES) if manipulator else []
    parameters.fingertip_radius = description.fingertip_radius
    bodies = []
    for body in description.hydro_bodies:
        block = _coefficients_of(robot, body.kind)
        hydro = _core.HydroBodyParameters()
        hydro.name = body.name
        hydro.link = body.link
        hydro.origin = body.origin
        hydro.added_mass = np.asarray(block.added_mass, dtype=float)
        hydro.linear_damping = np.asarray(block.linear_damping, dtype=float)
        hydro.quadratic_damping = np.asarray(block.quadratic_damping, dtype=float)
        hydro.volume = body.volume
        bodies.append(hydro)
    parameters.hydro_bodies = bodies

    core_object = _core.ObjectParameters()
    core_object.enabled = options.object_enabled
    core_object.radius = obj.radius
    core_object.half_length = 0.5 * obj.length
    core_object.mass = obj.mass
    core_object.inertia = obj.inertia
    core_object.volume = obj.volume
    parameters.object = core_object

    thrusters = robot.thrusters
    actuators = _core.ActuatorParameters()
    actuators.thruster_positions = list(np.asarray(thrusters.positions, dtype=float).reshape(-1, 3))
    actuators.thruster_directions = list(np.asarray(thrusters.directions, dtype=float).reshape(-1, 3))
    actuators.max_thrust = thrusters.max_thrust
    actuators.thrust_rate_limit = thrusters.thrust_rate_limit
    arm, gripper = robot.arm, robot.gripper
    n_fingers = len(FINGERTIP_FRAMES) * 2 if manipulator else 0
    n_arm = 7 if manipulator else 0

    def per_joint(arm_values: list[float], finger_value: float) -> np.ndarray:
        return np.array(list(arm_values)[:n_arm] + [finger_value] * n_fingers)

    actuators.effort_limit = per_joint(arm.effort_limit, gripper.effort_limit)
    actuators.effort_rate_limit = per_joint(arm.effort_rate_limit, gripper.effort_rate_limit)
    actuators.joint_damping = per_joint([arm.joint_damping] * 7, gripper.joint_damping)
    actuators.armature = per_joint([arm.armature] * 7, gripper.armature)
    actuators.stop_stiffness = per_joint([arm.stop_stiffness] * 7, gripper.stop_stiffness)
    actuators.stop_damping = per_joint([arm.stop_damping] * 7, gripper.stop_damping)
    parameters.actuators = actuators

    environment = _core.EnvironmentParameters()
    environment.water_density = robot.water_density
    environment.gravity = robot.gravity
    environment.gravity_enabled = options.gravity
    environment.buoyancy_enabled = options.buoyancy
    environment.hydrodynamics_enabled = options.hydrodynamics
    environment.added_mass_enabled = options.added_mass
    environment.contacts_enabled = options.contacts
    environment.floor_z = options.floor_z
    environment.current = np.asarray(options.current, dtype=float)
    environment.current_amplitude = np.asarray(options.current_amplitude, dtype=float)
    environment.current_period = options.current_period
    parameters.environment = environment

    contact = _core.ContactParameters()
    for key, value in robot.contact.model_dump().items():
        setattr(contact, key, value)
    parameters.contact = contact

    integrator = _core.IntegratorParameters()
    integrator.scheme = options.scheme
    integrator.step = options.step
    parameters.integrator = integrator
    return parameters


@dataclass(frozen=True)
class Evaluation:
    """What one evaluation of the dynamics at the current state gives."""

    contacts: list[Contact]
    fingertip_wrenches: Array  # rows [f, tau] of each fingertip in its finger_N_tip frame [N, N m]
    vehicle_linear_acceleration: Array  # classical acceleration of the CG in base_link [m/s^2]
    vehicle_angular_acceleration: Array  # base_link [rad/s^2]


class IAUVModel:
    """The whole I-AUV (vehicle, arm, gripper), the object and the sea floor, stepped in time.

    Args:
        robot: the robot's parameters (its description, published on robot_description).
        obj: the object.
        options: environment and solver settings.
        manipulator: False for the vehicle alone.
        check_coefficients: False skips the check of the derived coefficients against their formulas
            (for experiments that change a coefficient on purpose, such as turning damping off).
        model_error: how the simulated robot differs from its description (None: not at all).
    """

    def __init__(
        self,
        robot: Robot,
        obj: ObjectModel,
        options: PhysicsOptions,
        manipulator: bool = True,
        check_coefficients: bool = True,
        model_error: ModelError | None = None,
    ) -> None:
        if check_coefficients:
            check_hydrodynamic_coefficients(robot)
        if not options.step > 0.0:
            raise ValueError("the integration step must be positive")
        self.robot = robot
        self.object = obj
        self.options = options
        self.description = build_robot_description(robot, manipulator=manipulator)
        simulated = with_model_error(robot, model_error) if model_error is not None else robot
        simulated_description = (
            self.description if simulated is robot else build_robot_description(simulated, manipulator=manipulator)
        )
        self.core_parameters = build_core_parameters(simulated, obj, options, simulated_description)
        self.core = _core.Multibody(self.core_parameters)
        self.joint_names: list[str] = list(ACTUATED_JOINTS) if manipulator else []

    # -- time ------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.core.time

    def steps_for(self, duration: float) -> int:
        """Number of integration steps in `duration` seconds (must be a whole number of steps)."""
        steps = round(duration / self.options.step)
        if steps < 1 or not math.isclose(steps * self.options.step, duration, rel_tol=1e-9, abs_tol=1e-12):
            raise ValueError(f"{duration} s is not a whole number of {self.options.step} s steps")
        return steps

    def advance(self, duration: float) -> None:
        """Integrate for `duration` seconds with the commands held (zero-order hold)."""
        self.core.step(self.steps_for(duration))

    # -- state -----------------------------------------------------------------------------------
    def set_state(
        self,
        vehicle: RigidBodyState,
        joint_positions: Array | None = None,
        joint_velocities: Array | None = None,
        obj: RigidBodyState | None = None,
    ) -> None:
        n = len(self.joint_names)
        q = np.concatenate(
            [vehicle.position, vehicle.orientation, np.zeros(n) if joint_positions is None else joint_positions]
        )
        v = np.concatenate(
            [
                vehicle.linear_velocity,
                vehicle.angular_velocity,
                np.zeros(n) if joint_velocities is None else joint_velocities,
            ]
        )
        obj = obj or self.object_state()
        self.core.set_state(
            q,
            v,
            np.concatenate([obj.position, obj.orientation]),
            np.concatenate([obj.linear_velocity, obj.angular_velocity]),
        )

    def vehicle_state(self) -> RigidBodyState:
        q, v = self.core.q(), self.core.v()
        return RigidBodyState(q[:3].copy(), q[3:7].copy(), v[:3].copy(), v[3:6].copy())

    def object_state(self) -> RigidBodyState:
        q, v = self.core.object_q(), self.core.object_v()
        return RigidBodyState(q[:3].copy(), q[3:7].copy(), v[:3].copy(), v[3:6].copy())

    def joint_positions(self) -> Array:
        return self.core.q()[7:].copy()

    def joint_velocities(self) -> Array:
        return self.core.v()[6:].copy()

    # -- commands --------------------------------------------------------------------------------
    def set_commands(self, thrust: Array, effort: Array) -> None:
        """Thrust per thruster [N] and effort per actuated joint [N m], held until the next call."""
        self.core.set_commands(np.asarray(thrust, dtype=float), np.asarray(effort, dtype=float))

    def applied_thrust(self) -> Array:
        return self.core.applied_thrust()

    def applied_effort(self) -> Array:
        return self.core.applied_effort()

    # -- outputs ---------------------------------------------------------------------------------
    def evaluation(self) -> Evaluation:
        """Contacts, fingertip wrenches and the vehicle's acceleration at the current state, from one
        evaluation of the dynamics."""
        e = self.core.evaluation()
        contacts = [
            Contact(
                c.kind,
                c.body_a,
                c.body_b,
                c.point_a,
                c.point_b,
                c.normal,
                c.penetration,
                c.normal_force,
                c.tangential_force,
                c.force,
                c.sliding_velocity,
            )
            for c in e.contacts
        ]
        v = self.core.v()
        dv = e.acceleration
        return Evaluation(contacts, e.fingertip_wrenches, dv[:3] + np.cross(v[3:6], v[:3]), dv[3:6].copy())

    def contacts(self) -> list[Contact]:
        return self.evaluation().contacts

    def fingertip_wrenches(self) -> Array:
        """Contact force and moment on each fingertip in its finger_N_tip frame, rows [f, tau]."""
        return self.core.fingertip_wrenches()

    def frame_placement(self, frame: str) -> Array:
        """4x4 world placement of a URDF frame (or 'object')."""
        return self.core.frame_placement(frame)

    def frame_velocity(self, frame: str) -> Array:
        """[v, w] of a frame's origin in world axes."""
        return self.core.frame_velocity(frame)

    def vehicle_acceleration(self) -> tuple[Array, Array]:
        """Classical linear acceleration of the CG and angular acceleration, both in base_link [m/s^2, rad/s^2]."""
        dv = self.core.acceleration()
        v = self.core.v()
        return dv[:3] + np.cross(v[3:6], v[:3]), dv[3:6].copy()
