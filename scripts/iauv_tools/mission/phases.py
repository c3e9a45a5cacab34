"""The mission's phases and their transitions (paper, section "Task description"). Pure.

Each tick the sequencer measures the situation (Observation) and the machine decides the phase; every
transition depends on a measured condition held for a while, never on a fixed time, and every phase has
a timeout. Failures end in ABORTED with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from iauv_control.grasp_targets import GraspGeometry, raised, turn_about_z, turn_for_palm

PHASES = ["IDLE", "NAVIGATION", "TRACKING", "POSITIONING", "GRASPING", "LIFTING", "COMPLETED", "ABORTED"]
IDLE, NAVIGATION, TRACKING, POSITIONING, GRASPING, LIFTING, COMPLETED, ABORTED = range(8)


@dataclass(frozen=True)
class PhaseSettings:
    seen_frames: int = 2  # consecutive valid pose estimates that mean "in view"
    seen_sigma: float = 0.05  # [m] an estimate counts as seen when its position sigma is below this
    threshold_distance: float = 1.0  # [m] palm to object: the hemisphere that starts the positioning
    lost_time: float = 3.0  # [s] without a pose estimate while tracking: lost (later the track holds the
    # object's pose: it rests on the floor, and the hand over it hides it from the camera)
    aligned_angle: float = 0.15  # [rad] hand axis to object axis, to start grasping
    aligned_offset: float = 0.015  # [m] palm off its positioning goal, across the object's axis
    aligned_height: float = 0.02  # [m] palm off its positioning goal, along the object's axis
    aligned_time: float = 0.3  # [s] held
    grip_fraction: float = 0.6  # of the force setpoint on every finger: grasped
    grip_time: float = 0.3  # [s] held
    slip_fraction: float = 0.2  # below this on any finger while lifting: slipping
    slip_time: float = 0.5  # [s] held
    carried_distance: float = 0.03  # [m] palm to its carry position: the arm reached its final configuration
    carried_time: float = 0.5  # [s]
    timeouts: dict[str, float] = field(
        default_factory=lambda: {
            "NAVIGATION": 60.0,
            "TRACKING": 40.0,
            "POSITIONING": 15.0,
            "GRASPING": 10.0,
            "LIFTING": 15.0,
        }
    )


@dataclass(frozen=True)
class Observation:
    time: float  # [s]
    pose_valid: bool | None  # a camera frame at this tick: was a pose found (None: no frame)
    palm_to_object: float | None  # [m] palm to the object's estimated centre of mass
    axis_angle: float | None  # [rad] hand axis vs the object's axis (pointing down it)
    axis_offset: float | None  # [m] palm off the object's axis
    height_error: float | None  # [m] palm height above the object's centre minus the positioning goal's
    finger_forces: tuple[float, float, float]  # [N] normal contact forces
    force_setpoint: float  # [N]
    palm_to_carry: float | None  # [m]
    failure: str | None = None  # e.g. "navigation exited"


@dataclass(frozen=True)
class HandMeasures:
    distance: float  # [m] palm to the object's centre of mass
    axis_angle: float  # [rad] hand axis vs the object's axis, pointing down it
    axis_offset: float  # [m] palm off the positioning goal, across the object's axis
    height_error: float  # [m] palm above the positioning goal, along the object's axis


def hand_measures(palm_in_object: pin.SE3, grasp: GraspGeometry, safety_height: float) -> HandMeasures:
    """Where the palm is relative to the object and to the positioning goal (the planned palm, turned
    about the object's axis to the palm's roll, raised by the safety height); object frame."""
    p = palm_in_object.translation
    goal = raised(turn_about_z(grasp, turn_for_palm(grasp, palm_in_object)).palm, safety_height).translation
    return HandMeasures(
        distance=float(np.linalg.norm(p)),
        axis_angle=math.acos(max(-1.0, min(1.0, float(-palm_in_object.rotation[2, 0])))),
        axis_offset=float(np.hypot(p[0] - goal[0], p[1] - goal[1])),
        height_error=float(p[2] - goal[2]),
    )


class PhaseMachine:
    def __init__(self, settings: PhaseSettings) -> None:
        self.settings = settings
        self.phase = IDLE
        self.reason = "waiting for the start"
        self.phase_start = 0.0
        self.transitions = 0
        self.history: list[tuple[float, int, str]] = []
        self.consecutive_seen = 0
        self.last_seen: float | None = None
        self.held_since: float | None = None
        self.slip_since: float | None = None

    def enter(self, time: float, phase: int, reason: str) -> None:
        self.phase, self.reason, self.phase_start = phase, reason, time
        self.transitions += 1
        self.history.append((time, phase, reason))
        self.held_since = None
        self.slip_since = None

    def held(self, condition: bool, time: float, duration: float) -> bool:
        if not condition:
            self.held_since = None
            return False
        if self.held_since is None:
            self.held_since = time
        return time - self.held_since >= duration

    def start(self, time: float) -> None:
        if self.phase == IDLE:
            self.enter(time, NAVIGATION, "the stack is up: cruise")

    def abort(self, time: float, reason: str) -> None:
        if self.phase not in (COMPLETED, ABORTED):
            self.enter(time, ABORTED, reason)

    def step(self, o: Observation) -> int:
        s, t = self.settings, o.time
        if self.phase in (IDLE, COMPLETED, ABORTED):
            return self.phase
        if o.failure:
            self.abort(t, o.failure)
            return self.phase
        if o.pose_valid is not None:
            self.consecutive_seen = self.consecutive_seen + 1 if o.pose_valid else 0
            if o.pose_valid:
                self.last_seen = t
        name = PHASES[self.phase]
        if t - self.phase_start > s.timeouts.get(name, float("inf")):
            self.abort(t, f"{name.lower()} timed out after {s.timeouts[name]:.0f} s")
            return self.phase
        if self.phase == TRACKING and self.last_seen is not None and t - self.last_seen > s.lost_time:
            self.abort(t, f"object lost: no pose estimate for {s.lost_time:.0f} s")
            return self.phase
        if self.phase == NAVIGATION and self.consecutive_seen >= s.seen_frames:
            self.enter(t, TRACKING, f"object in view ({self.consecutive_seen} frames with a pose)")
        elif self.phase == TRACKING and o.palm_to_object is not None and o.palm_to_object <= s.threshold_distance:
            self.enter(t, POSITIONING, f"gripper within {s.threshold_distance:.2f} m of the object")
        elif self.phase == POSITIONING:
            aligned = (
                o.axis_angle is not None
                and o.axis_angle <= s.aligned_angle
                and o.axis_offset <= s.aligned_offset
                and abs(o.height_error) <= s.aligned_height
            )
            if self.held(aligned, t, s.aligned_time):
                self.enter(t, GRASPING, "hand over the object and aligned with its axis")
        elif self.phase == GRASPING:
            gripping = min(o.finger_forces) >= s.grip_fraction * o.force_setpoint
            if self.held(gripping, t, s.grip_time):
                self.enter(t, LIFTING, f"all fingers at >= {s.grip_fraction:.0%} of the force setpoint")
        elif self.phase == LIFTING:
            slipping = min(o.finger_forces) < s.slip_fraction * o.force_setpoint
            if slipping:
                self.slip_since = t if self.slip_since is None else self.slip_since
                if t - self.slip_since >= s.slip_time:
                    self.abort(t, "grasp slipping: a finger lost its contact force")
                    return self.phase
            else:
                self.slip_since = None
            carried = o.palm_to_carry is not None and o.palm_to_carry <= s.carried_distance
            if self.held(carried and not slipping, t, s.carried_time):
                self.enter(t, COMPLETED, "cylinder lifted and carried to the final configuration")
        return self.phase
