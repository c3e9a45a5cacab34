"""The simulator's parameter schemas: the robot (config/iauv.yaml, Tables 1-7), the scenario, physics
and sensors (config/scenario.yaml), with the object of iauv_common (config/object.yaml). Pure.

Every value lives once, in the YAML files, beside its source or derivation; these schemas give each
its type, unit and range, and the checks that tie values together (docs/parameters.md is generated
from them). The derived hydrodynamic coefficients are checked against their formulas by
physics.model.check_hydrodynamic_coefficients when the model is built.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Literal

from iauv_common.contract import COMMAND_TOPICS
from iauv_common.object_model import ObjectModel
from iauv_common.validation import Schema, Vector2, Vector3, Vector6, Vector7, field
from pydantic import model_validator

# -- the robot (config/iauv.yaml) ------------------------------------------------------------------


class VehicleBody(Schema):
    length: float = field("L (Table 1)", "m", gt=0.0)
    breadth: float = field("B (Table 1)", "m", gt=0.0)
    height: float = field("H (Table 1)", "m", gt=0.0)
    mass: float = field("mass in air (Table 1)", "kg", gt=0.0)
    inertia: Vector3 = field("[Ixx, Iyy, Izz] about the CG (uniform box)", "kg m^2")
    buoyancy_ratio: float = field("displaced water mass / vehicle mass (the paper's 1% excess)", gt=0.0)
    centre_of_buoyancy: Vector3 = field("centre of buoyancy in base_link", "m")
    added_mass: Vector6 = field("diag(M_A) of the equivalent ellipsoid", "kg, kg m^2")
    drag_coefficients: list[float] = field("[Cd_x, Cd_y, Cd_z, Cd_rotation]", min_length=4, max_length=4)
    quadratic_damping: Vector6 = field("diag(D_q), derived from the drag coefficients", "N s^2/m^2, N m s^2")
    reference_speed: float = field("speed the quadratic drag is linearised at", "m/s", gt=0.0)
    linear_damping: Vector6 = field("diag(D_l) = D_q * reference_speed", "N s/m, N m s")


class Arm(Schema):
    mount_position: Vector3 = field("D-H frame <0> in base_link", "m")
    mount_rpy: Vector3 = field("D-H frame <0> orientation in base_link (URDF rpy)", "rad")
    dh_a: Vector7 = field("D-H a (Table 2)", "m")
    dh_alpha: Vector7 = field("D-H alpha (Table 2)", "rad")
    dh_d: Vector7 = field("D-H d (Table 2); d7 is the tube from wrist to flange", "m")
    dh_theta_offset: Vector7 = field("D-H theta offsets (Table 2)", "rad")
    link_length: float = field("arm and forearm length (Table 3)", "m", gt=0.0)
    link_radius: float = field("arm and forearm radius (Table 3)", "m", gt=0.0)
    link_mass: float = field("arm and forearm mass (Table 3)", "kg", gt=0.0)
    link_inertia: Vector3 = field("[axial, transverse, transverse] (Table 3)", "kg m^2")
    housing_radius: float = field("joint housing radius (links 1, 2, 4, 6)", "m", gt=0.0)
    housing_length: float = field("joint housing length", "m", gt=0.0)
    housing_mass: float = field("joint housing mass", "kg", gt=0.0)
    tube_outer_radius: float = field("link 7 tube outer radius", "m", gt=0.0)
    tube_wall: float = field("link 7 tube wall", "m", gt=0.0)
    tube_density: float = field("link 7 tube density", "kg/m^3", gt=0.0)
    position_limit: Vector7 = field("symmetric joint limits", "rad")
    velocity_limit: Vector7 = field("joint speed limits (URDF <limit velocity>)", "rad/s")
    effort_limit: Vector7 = field("drive torque saturation", "N m")
    effort_rate_limit: Vector7 = field("drive torque rate limit", "N m/s")
    armature: float = field("reflected rotor inertia per joint", "kg m^2", ge=0.0)
    joint_damping: float = field("viscous friction of the drives", "N m s/rad", ge=0.0)
    stop_stiffness: float = field("end-stop stiffness", "N m/rad", ge=0.0)
    stop_damping: float = field("end-stop damping", "N m s/rad", ge=0.0)


class Gripper(Schema):
    mount_angle: float = field("bend of the hand on the flange about the flange's y axis", "rad")
    hand_radius: float = field("hand radius", "m", gt=0.0)
    hand_length: float = field("hand length", "m", gt=0.0)
    hand_mass: float = field("hand mass (Table 4)", "kg", gt=0.0)
    hand_inertia: Vector3 = field("[axial, transverse, transverse] (Table 4)", "kg m^2")
    phalanx_length: float = field("a8 = a9 (Table 5)", "m", gt=0.0)
    phalanx_radius: float = field("finger radius", "m", gt=0.0)
    phalanx_mass: float = field("phalanx mass (Table 4)", "kg", gt=0.0)
    phalanx_inertia: Vector3 = field("[axial, transverse, transverse] (Table 4)", "kg m^2")
    fingertip_radius: float = field("fingertip sphere radius", "m", gt=0.0)
    fingertip_frame_angle: float = field("fingertip frame rotation from the second phalanx", "rad")
    finger_angles: Vector3 = field("finger positions about the hand's axis (finger_1 = thumb)", "rad")
    position_limit: Vector2 = field("[joint_1, joint_2] symmetric limits", "rad")
    velocity_limit: float = field("finger joint speed limit", "rad/s", gt=0.0)
    effort_limit: float = field("finger drive torque saturation", "N m", gt=0.0)
    effort_rate_limit: float = field("finger drive torque rate limit", "N m/s", gt=0.0)
    armature: float = field("finger drives' reflected rotor inertia", "kg m^2", ge=0.0)
    joint_damping: float = field("finger gearhead viscous friction", "N m s/rad", ge=0.0)
    stop_stiffness: float = field("finger end-stop stiffness", "N m/rad", ge=0.0)
    stop_damping: float = field("finger end-stop damping", "N m s/rad", ge=0.0)
    camera_offset: float = field("camera_optical in front of the palm centre", "m", ge=0.0)


class SensorMounts(Schema):
    imu_position: Vector3 = field("imu_link in base_link", "m")
    dvl_position: Vector3 = field("dvl_link in base_link", "m")
    pressure_position: Vector3 = field("pressure_link in base_link", "m")
    gps_position: Vector3 = field("gps_link (antenna) in base_link", "m")


class Thrusters(Schema):
    positions: list[float] = field("flattened [x, y, z] of each thruster in base_link (eq 37)", "m")
    directions: list[float] = field("flattened unit thrust directions in base_link (eq 37)")
    max_thrust: float = field("thrust saturation", "N", gt=0.0)
    thrust_rate_limit: float = field("thrust rate limit", "N/s", gt=0.0)

    @model_validator(mode="after")
    def _triples(self) -> Thrusters:
        if len(self.positions) % 3 or len(self.positions) != len(self.directions) or not self.positions:
            raise ValueError("positions and directions need one [x, y, z] triple per thruster")
        return self


class BodyCoefficients(Schema):
    added_mass: Vector6 = field("diag(M_A) in the body's hydrodynamic frame", "kg, kg m^2")
    quadratic_damping: Vector6 = field("diag(D_q)", "N s^2/m^2, N m s^2")
    linear_damping: Vector6 = field("diag(D_l)", "N s/m, N m s")


class Hydrodynamics(Schema):
    cross_flow_drag_coefficient: float = field("Cd of the cylinders' cross flow", gt=0.0)
    axial_drag_coefficient: float = field("Cd of the cylinders' axial flow", gt=0.0)
    reference_speed: float = field("speed the quadratic drag is linearised at", "m/s", gt=0.0)
    arm_link: BodyCoefficients
    housing: BodyCoefficients
    tube: BodyCoefficients
    hand: BodyCoefficients
    phalanx: BodyCoefficients


class Contact(Schema):
    stiffness: float = field("k_n (Table 6)", "N/m", gt=0.0)
    damping: float = field("c_n (Table 6)", "N s/m", ge=0.0)
    static_friction: float = field("mu_s (Table 6)", ge=0.0)
    kinetic_friction: float = field("mu_k (Table 6)", ge=0.0)
    friction_curve: float = field("k of eq 19 (Table 6)", "s/m", ge=0.0)
    bristle_stiffness: float = field("LuGre sigma_0", "N/m", gt=0.0)
    bristle_damping: float = field("LuGre sigma_1", "N s/m", ge=0.0)
    minimum_friction_force: float = field("g_min of the bristle relaxation", "N", gt=0.0)
    bristle_release_time: float = field("bristles relax in this time once a contact opens", "s", gt=0.0)
    maximum_bristle_rate: float = field("cap on sigma_0 |s| / g", "1/s", gt=0.0)
    bristle_damping_velocity: float = field("v_d of the fading bristle damping", "m/s", gt=0.0)
    floor_rim_points: int = field("points per rim tested against the floor", ge=3)


class Robot(Schema):
    water_density: float = field("sea water density", "kg/m^3", gt=0.0)
    gravity: float = field("gravity", "m/s^2", gt=0.0)
    vehicle: VehicleBody
    arm: Arm
    gripper: Gripper
    sensors: SensorMounts
    thrusters: Thrusters
    hydrodynamics: Hydrodynamics
    contact: Contact


# -- the scenario, physics and sensors (config/scenario.yaml) --------------------------------------


class Physics(Schema):
    scheme: Literal["dormand_prince5", "rk4", "heun2", "euler"] = field("fixed-step integrator (docs/model.md)")
    step: float = field("integration step", "s", gt=0.0, le=0.01)
    gravity: bool = field("gravity on")
    buoyancy: bool = field("buoyancy on")
    hydrodynamics: bool = field("added mass, Coriolis of the fluid, damping, Froude-Krylov on")
    added_mass: bool = field("added mass on")
    contacts: bool = field("contacts on")


class ModelError(Schema):
    """How the simulated robot differs from the robot described on robot_description (the stack's model)."""

    mass: float = field("every mass and inertia of the robot times this (its volume unchanged)", gt=0.0)
    damping: float = field("every linear and quadratic damping coefficient times this", ge=0.0)
    added_mass: float = field("every added mass times this", ge=0.0)


class Scenario(Schema):
    initial_depth: float = field("depth of the vehicle's CG at start", "m", gt=0.0)
    arm_rest: Vector7 = field("arm joints at start", "rad")
    fingers_rest: Vector6 = field("finger joints at start", "rad")
    object_position: Vector2 = field("object centre, x and y in world", "m")
    object_yaw: float = field("object yaw in world", "rad")
    object_depth: float = field("object centre below the vehicle's initial CG", "m")
    current: Vector3 = field("ocean current in world", "m/s")
    current_amplitude: Vector3 = field("sinusoidal part of the current", "m/s")
    current_period: float = field("period of the sinusoidal part; 0 for a constant current", "s", ge=0.0)
    model_error: ModelError


class Gps(Schema):
    rate: float = field("sample rate", "Hz", gt=0.0)
    horizontal_sigma: float = field("noise per horizontal axis", "m", ge=0.0)
    vertical_sigma: float = field("vertical noise", "m", ge=0.0)
    datum_latitude: float = field("latitude of the world origin", "deg", ge=-90.0, le=90.0)
    datum_longitude: float = field("longitude of the world origin", "deg", ge=-180.0, le=180.0)
    lose_fix_underwater: bool = field("no fix while the antenna is deeper than fix_depth")
    fix_depth: float = field("antenna depth beyond which the fix is lost", "m", ge=0.0)


class Pressure(Schema):
    rate: float = field("sample rate", "Hz", gt=0.0)
    depth_sigma: float = field("noise as a depth of sea water", "m", ge=0.0)
    atmospheric_pressure: float = field("pressure at the surface", "Pa", gt=0.0)


class ImuSensor(Schema):
    rate: float = field("sample rate", "Hz", gt=0.0)
    orientation_sigma: float = field("orientation noise per axis", "rad", ge=0.0)
    gyro_noise_density: float = field("gyro white noise density", "rad/s/sqrt(Hz)", ge=0.0)
    accel_noise_density: float = field("accelerometer white noise density", "m/s^2/sqrt(Hz)", ge=0.0)
    gyro_bias: Vector3 = field("constant gyro bias", "rad/s")
    gyro_bias_random_walk: float = field("gyro bias random walk", "rad/s/sqrt(s)", ge=0.0)

    @property
    def gyro_sigma(self) -> float:
        """Per-sample gyro noise [rad/s]: density sqrt(rate)."""
        return self.gyro_noise_density * math.sqrt(self.rate)

    @property
    def accel_sigma(self) -> float:
        """Per-sample accelerometer noise [m/s^2]."""
        return self.accel_noise_density * math.sqrt(self.rate)


class Dvl(Schema):
    rate: float = field("sample rate", "Hz", gt=0.0)
    velocity_sigma: float = field("noise per axis", "m/s", ge=0.0)
    minimum_altitude: float = field("bottom lock from this altitude", "m", ge=0.0)
    maximum_altitude: float = field("bottom lock up to this altitude", "m", gt=0.0)


class Rate(Schema):
    rate: float = field("sample rate", "Hz", gt=0.0)


BACKGROUND_SCALE = 4  # the camera shades the water and the floor at 1/4 resolution and upscales them


class Camera(Schema):
    rate: float = field("frame rate", "Hz", gt=0.0)
    width: int = field(f"image width (a multiple of {BACKGROUND_SCALE})", "px", ge=16)
    height: int = field(f"image height (a multiple of {BACKGROUND_SCALE})", "px", ge=16)
    horizontal_fov: float = field("horizontal field of view", "rad", gt=0.1, lt=3.0)
    pixel_noise_sigma: float = field("Gaussian pixel noise per channel", "grey levels", ge=0.0)
    attenuation: bool = field("underwater light attenuation (Beer-Lambert, per channel)")
    attenuation_coefficients: Vector3 = field("red, green, blue attenuation", "1/m")
    water_colour: list[int] = field("[r, g, b] of the water far away", min_length=3, max_length=3)
    outage_start: float = field("sim time at which the camera stops publishing (occluded, failed)", "s", ge=0.0)
    outage_duration: float = field("how long it publishes no frame from outage_start (0: never)", "s", ge=0.0)

    def out(self, time: float) -> bool:
        """Whether `time` [s] of sim time falls in the outage."""
        return self.outage_start <= time < self.outage_start + self.outage_duration

    @model_validator(mode="after")
    def _background_grid(self) -> Camera:
        if self.width % BACKGROUND_SCALE or self.height % BACKGROUND_SCALE:
            raise ValueError(f"width and height must be multiples of {BACKGROUND_SCALE}")
        return self

    @property
    def focal_length(self) -> float:
        """fx = fy [px] of the ideal pinhole."""
        return 0.5 * self.width / math.tan(0.5 * self.horizontal_fov)

    @property
    def principal_point(self) -> tuple[float, float]:
        """(cx, cy) [px]: the image centre, pixel centres at integer coordinates."""
        return 0.5 * (self.width - 1), 0.5 * (self.height - 1)


class Sensors(Schema):
    stamp_offset: float = field(
        "every sensor message but joint_states is stamped this long before its tick (another world's clock)",
        "s",
        ge=0.0,
        lt=0.1,
    )
    gps: Gps
    pressure: Pressure
    imu: ImuSensor
    dvl: Dvl
    wrench: Rate
    camera: Camera


class SafeState(Schema):
    arm_stiffness: float = field("PD hold of the arm's joints", "N m/rad", ge=0.0)
    arm_damping: float = field("PD hold of the arm's joints", "N m s/rad", ge=0.0)
    finger_stiffness: float = field("PD hold of the finger joints", "N m/rad", ge=0.0)
    finger_damping: float = field("PD hold of the finger joints", "N m s/rad", ge=0.0)


class Simulator(Schema):
    seed: int = field("seed of the one generator behind every noise", ge=0)
    stepping: Literal["lockstep", "realtime"] = field("docs/interfaces.md, Stepping")
    control_period: float = field("one tick", "s", gt=0.0, le=0.1)
    startup: Literal["auto", "handshake", "peers"] = field(
        "before tick 0: wait for stack/ready (handshake), for a publisher on each command topic and "
        "startup_settle (peers, contract v1), or the handshake if some node publishes stack/ready (auto)"
    )
    lockstep_commands: list[Literal[COMMAND_TOPICS]] = field("command topics a lockstep tick waits for", min_length=1)
    lockstep_timeout: float = field("a lockstep tick waits this long for a silent topic", "s (wall)", gt=0.0)
    lockstep_first_timeout: float = field(
        "a lockstep tick waits this long for a topic's first answer (the stack's one-time work)", "s (wall)", gt=0.0
    )
    lockstep_live_timeout: float = field(
        "a lockstep tick waits this long for a topic whose publisher is alive by DDS liveliness (slow, not dead)",
        "s (wall)",
        gt=0.0,
    )
    command_timeout: float = field("a topic silent this long puts its actuators in the safe state", "s", gt=0.0)
    actuation_delay: int = field("the commands that answered tick k act from tick k + this", "ticks", ge=0, le=100)
    safe_state: SafeState
    lockstep_wait_for_peers: bool = field("peers start-up: wait for a publisher on every lockstep topic")
    startup_settle: float = field("peers start-up: extra wait after the peers appeared", "s (wall)", ge=0.0)
    realtime_factor: float = field("realtime stepping: sim seconds per wall second", gt=0.0)
    markers_rate: float = field("scene/markers", "Hz", gt=0.0)
    diagnostics_rate: float = field("diagnostics", "Hz (wall)", gt=0.0)
    ground_truth_rate: float = field("ground_truth/* and the truth on /tf", "Hz", gt=0.0)
    physics: Physics
    scenario: Scenario
    sensors: Sensors

    @property
    def period_ns(self) -> int:
        return round(self.control_period * 1e9)

    @model_validator(mode="after")
    def _rates_fit_the_tick(self) -> Simulator:
        tick = Fraction(self.period_ns, 1_000_000_000)
        for name, rate in rate_parameters(self).items():
            if Fraction(rate).limit_denominator(1_000_000) * tick > 1:
                raise ValueError(f"{name} of {rate} Hz is faster than the {self.control_period} s tick")
        return self


def rate_parameters(config: Simulator) -> dict[str, float]:
    """Every sampled stream of the simulator and its rate [Hz] (dotted parameter names)."""
    s = config.sensors
    return {
        "sensors.gps.rate": s.gps.rate,
        "sensors.pressure.rate": s.pressure.rate,
        "sensors.imu.rate": s.imu.rate,
        "sensors.dvl.rate": s.dvl.rate,
        "sensors.wrench.rate": s.wrench.rate,
        "sensors.camera.rate": s.camera.rate,
        "markers_rate": config.markers_rate,
        "ground_truth_rate": config.ground_truth_rate,
    }


class SimulatorParameters(Simulator):
    """Everything the simulator node declares: scenario.yaml, iauv.yaml (robot.*) and object.yaml (object.*)."""

    robot: Robot
    object: ObjectModel
