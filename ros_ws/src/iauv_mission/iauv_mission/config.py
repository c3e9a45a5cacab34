"""The sequencer's parameter schema (config/sequencer.yaml), beside the controllers' (iauv_control's
config/control.yaml, which the sequencer declares too). Pure."""

from __future__ import annotations

from iauv_common.contract import Phase
from iauv_common.validation import Schema, field
from pydantic import model_validator

from iauv_control.config import ControlParameters

TIMED_PHASES = ("NAVIGATION", "TRACKING", "POSITIONING", "GRASPING", "LIFTING")


class PhaseSettings(Schema):
    seen_frames: int = field("consecutive precise pose estimates that mean in view", ge=1)
    seen_sigma: float = field("an estimate is precise when its position sigma is below this", "m", gt=0.0)
    threshold_distance: float = field("palm to object that starts the positioning", "m", gt=0.0)
    lost_time: float = field("without a pose estimate while tracking: lost", "s", gt=0.0)
    aligned_angle: float = field("hand axis to object axis, to start grasping", "rad", gt=0.0)
    aligned_offset: float = field("palm off its positioning goal across the object's axis", "m", gt=0.0)
    aligned_height: float = field("palm off its positioning goal along the object's axis", "m", gt=0.0)
    aligned_time: float = field("alignment held", "s", ge=0.0)
    grip_fraction: float = field("of the grip force on every finger: grasped", gt=0.0, le=1.0)
    grip_time: float = field("grip held", "s", ge=0.0)
    slip_fraction: float = field("below this on any finger while lifting: slipping", gt=0.0, le=1.0)
    slip_time: float = field("slip held", "s", ge=0.0)
    carried_distance: float = field("palm to its carry position: carried", "m", gt=0.0)
    carried_time: float = field("carry held", "s", ge=0.0)
    lifted_height: float = field("palm above where it grasped, in the world, to complete", "m", ge=0.0)
    depth_tolerance: float = field("the vehicle off its reference depth", "m", gt=0.0)
    depth_time: float = field("held: the vehicle cannot hold its depth", "s", gt=0.0)
    timeouts: dict[str, float] = field("the longest each phase may last", "s")

    @model_validator(mode="after")
    def _timeouts(self) -> PhaseSettings:
        if set(self.timeouts) != set(TIMED_PHASES) or min(self.timeouts.values()) <= 0.0:
            raise ValueError(f"timeouts needs a positive duration for each of {', '.join(TIMED_PHASES)}")
        return self

    def timeout(self, phase: Phase) -> float:
        return self.timeouts.get(phase.name, float("inf"))


class SequencerParameters(ControlParameters):
    """What the sequencer declares: config/control.yaml and config/sequencer.yaml."""

    participants: list[str] = field("nodes whose readiness makes the stack ready")
    phases: PhaseSettings

    @model_validator(mode="after")
    def _balanced_fingers_count_as_gripping(self) -> SequencerParameters:
        floor = self.gripper.balance_floor
        if floor < 1.0 and floor <= self.phases.grip_fraction:
            raise ValueError(
                f"gripper.balance_floor ({floor}) must exceed phases.grip_fraction ({self.phases.grip_fraction}):"
                " a finger balanced down to its floor would never count as gripping"
            )
        return self
