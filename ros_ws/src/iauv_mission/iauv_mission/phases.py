"""The mission's phases and their transitions (paper, section "Task description"). Pure.

Each tick the sequencer measures the situation (Observation) and the machine decides the phase; every
transition depends on a measured condition held for a while, never on a fixed time, and every phase has
a timeout. Success is judged in the world: the grasped object must end lifted above where it was
grasped, whatever the vehicle did. A vehicle that cannot hold its depth aborts the mission. Failures end
in ABORTED with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from iauv_common.contract import ENDED_PHASES, Phase

from iauv_control.grasp_targets import GraspGeometry, raised, turn_about_z, turn_for_palm
from iauv_mission.config import PhaseSettings


@dataclass(frozen=True)
class Observation:
    time: float  # [s]
    frames_seen: tuple[bool, ...]  # the camera frames perceived since the last tick: a precise pose in each?
    palm_to_object: float | None  # [m] palm to the object's estimated centre of mass
    axis_angle: float | None  # [rad] hand axis vs the object's axis (pointing down it)
    axis_offset: float | None  # [m] palm off the object's axis
    height_error: float | None  # [m] palm height above the object's centre minus the positioning goal's
    finger_forces: tuple[float, float, float]  # [N] normal contact forces
    grip_force: float  # [N] the configured grip
    palm_to_carry: float | None  # [m]
    palm_height: float | None  # [m] world (odom) height of the palm
    depth_error: float | None  # [m] the vehicle's height minus its reference's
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
        self.phase = Phase.IDLE
        self.reason = "waiting for the start"
        self.phase_start = 0.0
        self.transitions = 0
        self.history: list[tuple[float, Phase, str]] = []
        self.consecutive_seen = 0
        self.last_seen: float | None = None
        self.held_since: float | None = None
        self.slip_since: float | None = None
        self.off_depth_since: float | None = None
        self.grasp_height: float | None = None  # world height of the palm when the grip was made

    def enter(self, time: float, phase: Phase, reason: str) -> None:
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
        if self.phase == Phase.IDLE:
            self.enter(time, Phase.NAVIGATION, "the stack is up: cruise")

    def abort(self, time: float, reason: str) -> None:
        if self.phase not in ENDED_PHASES:
            self.enter(time, Phase.ABORTED, reason)

    def step(self, o: Observation) -> Phase:
        s, t = self.settings, o.time
        if self.phase == Phase.IDLE or self.phase in ENDED_PHASES:
            return self.phase
        if o.failure:
            self.abort(t, o.failure)
            return self.phase
        for seen in o.frames_seen:
            self.consecutive_seen = self.consecutive_seen + 1 if seen else 0
            if seen:
                self.last_seen = t
        if t - self.phase_start > s.timeout(self.phase):
            self.abort(t, f"{self.phase.name.lower()} timed out after {s.timeout(self.phase):.0f} s")
            return self.phase
        if self.phase == Phase.TRACKING and self.last_seen is not None and t - self.last_seen > s.lost_time:
            self.abort(t, f"object lost: no pose estimate for {s.lost_time:.0f} s")
            return self.phase
        if o.depth_error is not None and abs(o.depth_error) > s.depth_tolerance:
            self.off_depth_since = t if self.off_depth_since is None else self.off_depth_since
            if t - self.off_depth_since >= s.depth_time:
                self.abort(
                    t,
                    f"the vehicle cannot hold its depth: {100 * o.depth_error:+.0f} cm off for {s.depth_time:.1f} s",
                )
                return self.phase
        else:
            self.off_depth_since = None
        if self.phase == Phase.NAVIGATION and self.consecutive_seen >= s.seen_frames:
            self.enter(t, Phase.TRACKING, f"object in view ({self.consecutive_seen} frames with a pose)")
        elif self.phase == Phase.TRACKING and o.palm_to_object is not None and o.palm_to_object <= s.threshold_distance:
            self.enter(t, Phase.POSITIONING, f"gripper within {s.threshold_distance:.2f} m of the object")
        elif self.phase == Phase.POSITIONING:
            aligned = (
                o.axis_angle is not None
                and o.axis_angle <= s.aligned_angle
                and o.axis_offset <= s.aligned_offset
                and abs(o.height_error) <= s.aligned_height
            )
            if self.held(aligned, t, s.aligned_time):
                self.enter(t, Phase.GRASPING, "hand over the object and aligned with its axis")
        elif self.phase == Phase.GRASPING:
            gripping = min(o.finger_forces) >= s.grip_fraction * o.grip_force
            if self.held(gripping, t, s.grip_time):
                self.enter(t, Phase.LIFTING, f"all fingers at >= {s.grip_fraction:.0%} of the grip force")
                self.grasp_height = o.palm_height
        elif self.phase == Phase.LIFTING:
            slipping = min(o.finger_forces) < s.slip_fraction * o.grip_force
            if slipping:
                self.slip_since = t if self.slip_since is None else self.slip_since
                if t - self.slip_since >= s.slip_time:
                    self.abort(t, "grasp slipping: a finger lost its contact force")
                    return self.phase
            else:
                self.slip_since = None
            carried = o.palm_to_carry is not None and o.palm_to_carry <= s.carried_distance
            lifted = self.lift(o) is not None and self.lift(o) >= s.lifted_height
            if self.held(carried and lifted and not slipping, t, s.carried_time):
                self.enter(
                    t,
                    Phase.COMPLETED,
                    f"cylinder lifted {100 * self.lift(o):.0f} cm and carried to the final configuration",
                )
        return self.phase

    def lift(self, o: Observation) -> float | None:
        """How far the palm is above where it grasped, in the world [m]."""
        if self.grasp_height is None or o.palm_height is None:
            return None
        return o.palm_height - self.grasp_height
