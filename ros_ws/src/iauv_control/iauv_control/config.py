"""The controllers' parameter schema (config/control.yaml, shared by the vehicle, arm and gripper
controllers and the mission's sequencer), and the algorithms' settings it gives. Pure.

What the robot's description carries (masses, joint limits, torque limits, the fingertip spheres) comes
from robot_description, not from here. What it does not carry (the thruster layout, the vehicle's
buoyancy, the drives' rotor inertia) is here, and tests/workspace/test_configuration_consistency.py
checks it against our simulator's robot.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from iauv_common import contract
from iauv_common.validation import Schema, Vector3, Vector6, Vector7, field
from pydantic import model_validator

from iauv_control.arm_reference import ArmMotion
from iauv_control.clik import ClikGains
from iauv_control.finger_control import FingerGains
from iauv_control.gripper_reference import GripperMotion
from iauv_control.joint_control import GainInertia, JointPidGains
from iauv_control.palm_correction import PalmCorrectionGains
from iauv_control.path_offset import PathOffsetSettings
from iauv_control.pid import PidGains
from iauv_control.thruster_allocation import ThrusterAllocation
from iauv_control.vehicle_control import RestoringForces


class ThrusterLayout(Schema):
    positions: list[float] = field("flattened [x, y, z] of each thruster in base_link (eq 37)", "m")
    directions: list[float] = field("flattened unit thrust directions in base_link (eq 37)")
    max_thrust: float = field("thrust saturation", "N", gt=0.0)

    @model_validator(mode="after")
    def _triples(self) -> ThrusterLayout:
        if len(self.positions) % 3 or len(self.positions) != len(self.directions) or not self.positions:
            raise ValueError("positions and directions need one [x, y, z] triple per thruster")
        return self

    def allocation(self) -> ThrusterAllocation:
        return ThrusterAllocation(
            np.asarray(self.positions, float).reshape(-1, 3),
            np.asarray(self.directions, float).reshape(-1, 3),
            self.max_thrust,
        )


class Vehicle(Schema):
    mass: float = field("the vehicle's mass for g(eta) (Table 1)", "kg", gt=0.0)
    buoyancy_ratio: float = field("displaced water mass / vehicle mass", gt=0.0)
    gravity: float = field("gravity", "m/s^2", gt=0.0)
    centre_of_buoyancy: Vector3 = field("centre of buoyancy in base_link (FLU)", "m")
    thrusters: ThrusterLayout
    kp: Vector6 = field(
        "proportional gains per DOF [x, y, z, roll, pitch, yaw] (eq 35)",
        "N/m, N m/rad",
    )
    kd: Vector6 = field("derivative gains per DOF (eq 35)", "N s/m, N m s/rad")
    ki: Vector6 = field("integral gains per DOF (eq 35)", "N/(m s), N m/(rad s)")
    payload_feedforward: bool = field(
        "counter the arm's weight in water on the vehicle (from the joint positions and the description's"
        " <buoyancy>) beside g(eta) in eq 34, instead of leaving it to the integral action"
    )
    integral_limit: Vector6 = field("the integral never asks for more than this", "N, N m")
    output_limit: Vector6 = field("generalized force limit of each PID", "N, N m")

    @model_validator(mode="after")
    def _non_negative(self) -> Vehicle:
        for name in ("kp", "kd", "ki", "integral_limit", "output_limit"):
            if min(getattr(self, name)) < 0.0:
                raise ValueError(f"{name} needs 6 values >= 0")
        return self

    def pid_gains(self) -> PidGains:
        return PidGains(
            *(np.asarray(getattr(self, k), float) for k in ("kp", "ki", "kd", "output_limit", "integral_limit"))
        )

    def restoring(self) -> RestoringForces:
        """The vehicle's own weight and buoyancy for the g(eta) compensation of eq 34 (FRD)."""
        weight = self.mass * self.gravity
        flip = np.diag([1.0, -1.0, -1.0])
        return RestoringForces(
            weight, self.buoyancy_ratio * weight, np.zeros(3), flip @ np.asarray(self.centre_of_buoyancy)
        )


class Reference(Schema):
    cruise_speed: float = field("cruise speed (Table 8)", "m/s", gt=0.0, le=0.5)
    acceleration_time: float = field("from rest to cruise (Table 8)", "s", gt=0.0)
    jerk_fraction: float = field("each end of the trapezoidal acceleration, as a fraction of the ramp", gt=0.0, le=0.5)
    heading: float = field("the path's heading in world", "rad")
    depth: float = field("the path's world z (0: the initial depth)", "m")
    object_distance: float = field("the object's distance beside the path the arm is laid out for (left > 0)", "m")
    path_offset_deadband: float = field("object deviations from object_distance that leave the path", "m", ge=0.0)
    path_offset_limit: float = field("the largest sideways move of the path (0: never)", "m", ge=0.0)
    path_offset_time_constant: float = field("of the path's sideways move", "s", gt=0.0)
    grasp_design_speed: float = field(
        "the fastest cruise speed the approach's and the grasp's durations are laid out for (faster, they"
        " shrink in proportion)",
        "m/s",
        gt=0.0,
    )

    def grasp_time_scale(self) -> float:
        """What the grasp's durations (the approach's shortest blends, the descent, and the fingers'
        delay, closing and squeeze) are multiplied by at the cruise speed: 1 up to grasp_design_speed,
        above it design / cruise, so that the vehicle travels no further during each than at the design
        speed: the hand arrives over the object at the grasp station and the lift starts where the arm
        still has the reach to follow the object [-]."""
        return min(1.0, self.grasp_design_speed / self.cruise_speed)

    def path_offset(self) -> PathOffsetSettings:
        return PathOffsetSettings(
            self.object_distance, self.path_offset_deadband, self.path_offset_limit, self.path_offset_time_constant
        )


class Arm(Schema):
    rest: Vector7 = field("joint angles at rest (navigation)", "rad")
    grasp_station: float = field("base_link x of the object when the hand arrives over it", "m")
    carry_position: Vector3 = field("palm in base_link at the end of the carry", "m")
    clik_position_gain: float = field("K_p of eq 30", "1/s", gt=0.0)
    clik_orientation_gain: float = field("K_o of eq 30", "1/s", gt=0.0)
    clik_damping: float = field("k of eq 31", ge=0.0)
    null_space_gain: float = field("manipulability gradient gain", ge=0.0)
    joint_limit_gain: float = field("joint-range gradient gain", "rad/s", ge=0.0)
    max_joint_speed: float = field("joint reference speed limit", "rad/s", gt=0.0)
    joint_bandwidth: float = field("joint PID closed-loop bandwidth (eq 32)", "Hz", gt=0.0)
    inertia_feedforward: bool = field("feed the reference's inertial torque M(q) qddot_r forward")
    joint_damping_ratio: float = field("joint PID damping ratio", gt=0.0)
    joint_integral_ratio: float = field("ki = kp w ratio", ge=0.0)
    joint_inertia_floor: Vector7 = field("least inertia the gains assume, per joint", "kg m^2")
    joint_gain_inertia: GainInertia = field(
        "the joint PIDs' gains from the whole joint-space inertia M(q) (matrix) or from its diagonal"
    )
    joint_integral_limit: float = field("torque the integral may hold", "N m", ge=0.0)
    armature: float = field("the drives' reflected rotor inertia (not in the URDF)", "kg m^2", ge=0.0)
    palm_correction_gain: float = field(
        "integral gain on the measured palm's position error, added to the CLIK's goal (0: off)", "1/s", ge=0.0
    )
    palm_correction_limit: float = field("the largest correction of the CLIK's goal", "m", ge=0.0)
    tracking_time: float = field("blend towards the watch point (eqs 21-23)", "s", gt=0.0)
    positioning_time: float = field("the shortest positioning blend", "s", gt=0.0)
    descend_time: float = field("blend down onto the grasp", "s", gt=0.0)
    lift_time: float = field("straight up", "s", gt=0.0)
    carry_time: float = field("to the carry pose", "s", gt=0.0)
    abort_time: float = field("back to rest after an abort", "s", gt=0.0)
    lift_height: float = field("straight up before carrying", "m", gt=0.0)
    safety_height: float = field(
        "the palm over its grasp pose while positioning (the paper's safety distance)", "m", ge=0.0
    )
    watch_position: Vector3 = field("palm in base_link while tracking (y mirrored to the object's side)", "m")

    def motion(self, grasp_time_scale: float = 1.0) -> ArmMotion:
        """ArmMotion, the tracking's and the shortest positioning's blends and the descent's multiplied
        by `grasp_time_scale` (Reference.grasp_time_scale)."""
        return ArmMotion(
            rest=np.asarray(self.rest, float),
            watch_position=np.asarray(self.watch_position, float),
            carry_position=np.asarray(self.carry_position, float),
            grasp_station=self.grasp_station,
            tracking_time=self.tracking_time * grasp_time_scale,
            positioning_time=self.positioning_time * grasp_time_scale,
            descend_time=self.descend_time * grasp_time_scale,
            lift_time=self.lift_time,
            carry_time=self.carry_time,
            abort_time=self.abort_time,
            lift_height=self.lift_height,
            safety_height=self.safety_height,
        )

    def clik_gains(self) -> ClikGains:
        """ClikGains (eqs 30-31)."""
        return ClikGains(
            self.clik_position_gain,
            self.clik_orientation_gain,
            self.clik_damping,
            self.null_space_gain,
            self.max_joint_speed,
            self.joint_limit_gain,
        )

    def palm_correction(self) -> PalmCorrectionGains:
        return PalmCorrectionGains(self.palm_correction_gain, self.palm_correction_limit)

    def joint_gains(self) -> JointPidGains:
        """JointPidGains (eq 32)."""
        return JointPidGains(
            self.joint_bandwidth,
            self.joint_damping_ratio,
            self.joint_integral_ratio,
            self.joint_integral_limit,
            self.armature,
            tuple(self.joint_inertia_floor),
            self.joint_gain_inertia,
        )


class Gripper(Schema):
    apparent_mass: float = field("M_df of eq 25", "kg", gt=0.0)
    stiffness: float = field("K_pf of eq 25", "N/m", ge=0.0)
    damping: float = field("K_df of eq 25", "N s/m", ge=0.0)
    force_proportional: float = field("K_ff of eq 27", ge=0.0)
    force_integral: float = field("K_if of eq 27", "1/s", ge=0.0)
    force_setpoint: float = field("f_d: the grip", "N", gt=0.0)
    force_limit: float = field("never commanded beyond", "N", gt=0.0)
    touch_force: float = field("each finger's force until all three touch", "N", gt=0.0)
    squeeze_time: float = field("from touch_force to force_setpoint once all three touch", "s", gt=0.0)
    reach_beyond: float = field("closing targets lie this far past the planned contacts", "m", ge=0.0)
    contact_threshold: float = field("sensed force that means contact", "N", gt=0.0)
    armature: float = field("the finger drives' reflected rotor inertia (not in the URDF)", "kg m^2", ge=0.0)
    open: list[float] = field("joint angles of an open finger", "rad", min_length=2, max_length=2)
    close_time: float = field("blend from open to the contact targets", "s", gt=0.0)
    close_delay: float = field("after the descent starts, the fingers start closing", "s", ge=0.0)
    open_time: float = field("blend open after an abort", "s", gt=0.0)
    balance_floor: float = field(
        "no finger's share of the grip below this once all three touch (iauv_control.grip_balance); 1: all"
        " press with f_d, as in the paper",
        ge=0.0,
        le=1.0,
    )

    @model_validator(mode="after")
    def _forces(self) -> Gripper:
        if not self.touch_force <= self.force_setpoint <= self.force_limit:
            raise ValueError("touch_force <= force_setpoint <= force_limit is required")
        return self

    def motion(self, grasp_time_scale: float = 1.0) -> GripperMotion:
        """GripperMotion, the closing's delay and duration and the squeeze multiplied by
        `grasp_time_scale` (Reference.grasp_time_scale)."""
        return GripperMotion(
            np.asarray(self.open, float),
            self.close_delay * grasp_time_scale,
            self.close_time * grasp_time_scale,
            self.open_time,
            self.reach_beyond,
            self.touch_force,
            self.force_setpoint,
            self.squeeze_time * grasp_time_scale,
        )

    def finger_gains(self, torque_limit: float) -> FingerGains:
        """FingerGains (eqs 24-27) with the drives' torque limit of robot_description [N m]."""
        return FingerGains(
            self.apparent_mass,
            self.stiffness,
            self.damping,
            self.force_proportional,
            self.force_integral,
            self.force_limit,
            self.contact_threshold,
            torque_limit,
        )


class AboveDesignSpeed(Schema):
    """What the arm and the grip take instead of their own values when the cruise speed is above
    reference.grasp_design_speed (ControlParameters puts them in place): the faster speeds keep the
    settings they were validated with whatever arm and gripper say for the paper's speeds."""

    joint_bandwidth: float = field("replaces arm.joint_bandwidth", "Hz", gt=0.0)
    max_joint_speed: float = field("replaces arm.max_joint_speed", "rad/s", gt=0.0)
    balance_floor: float = field("replaces gripper.balance_floor", ge=0.0, le=1.0)
    safety_height: float = field("replaces arm.safety_height", "m", ge=0.0)


class Tracking(Schema):
    position_drift: float = field("how fast the object track may forget its position", "m/sqrt(s)", ge=0.0)
    angle_drift: float = field("how fast it may forget its orientation", "rad/sqrt(s)", ge=0.0)
    restart_after: int = field("consecutive rejected estimates that restart the track", ge=1)


class ControlParameters(Schema):
    """Every controller (and the sequencer) declares the whole of config/control.yaml."""

    control_period: float = field("one tick", "s", gt=0.0, le=0.1)
    wait_for_phase: bool = field("wait for the phase the sequencer published for the previous tick")
    odometry_topic: Literal[contract.NAVIGATION_ODOM_LOCAL, contract.NAVIGATION_ODOM] = field(
        "the vehicle estimate the controllers act on"
    )
    thrust_command: Literal["auto", "stamped", "unstamped"] = field(
        "thrusters/command_stamped (contract v2), thrusters/command (v1), or as simulator/info says"
    )
    vehicle: Vehicle
    reference: Reference
    arm: Arm
    gripper: Gripper
    above_design_speed: AboveDesignSpeed
    tracking: Tracking

    @model_validator(mode="before")
    @classmethod
    def _above_design_speed(cls, data: Any) -> Any:
        """Above reference.grasp_design_speed, arm and gripper carry above_design_speed's values (an
        incomplete or mistyped tree is left to the fields' own validation to report)."""
        try:
            reference, arm, gripper, faster = (data[k] for k in ("reference", "arm", "gripper", "above_design_speed"))
            if not reference["cruise_speed"] > reference["grasp_design_speed"]:
                return data
            arm = arm | {k: faster[k] for k in ("joint_bandwidth", "max_joint_speed", "safety_height")}
            gripper = gripper | {"balance_floor": faster["balance_floor"]}
        except (KeyError, TypeError):
            return data
        return {**data, "arm": arm, "gripper": gripper}
