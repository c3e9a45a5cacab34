"""The fingers' references in each mission phase (section "Gripper's reference trajectory generation
and control"): fingertip targets from the grasp plan, the closing blend (eqs 21-23) and the grip force
setpoint. Pure.

Fingertip references are in each finger's frame 7. Open until the grasp; during GRASPING, after
`close_delay` (the palm is coming down), a blend of `close_time` from open to the planned contacts (the
contacts of the plan through the decoupling, eqs 28-29, so that they are where the palm will put them,
and `reach_beyond` past them, so that every finger touches although the palm is a few millimetres off
its plan; in contact the force regulator, not the position, sets how hard it presses). The fingers touch
with a light force until all three are in contact, then squeeze to the setpoint together: a finger that
touches first would otherwise push the object away before the others arrive. ABORTED opens the hand
from where it was.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from iauv_common.contract import Phase
from iauv_common.robot_model import FingerGeometry
from numpy.typing import NDArray

from iauv_control import finger_kinematics as fk
from iauv_control.grasp_targets import grasp_geometry
from iauv_control.trajectory import blend

Array = NDArray[np.float64]
CLOSED_PHASES = (Phase.LIFTING, Phase.COMPLETED)


@dataclass(frozen=True)
class GripperMotion:
    open_angles: Array  # joint angles of an open finger [rad]
    close_delay: float  # [s] after GRASPING starts
    close_time: float  # [s]
    open_time: float  # [s] after an abort
    reach_beyond: float  # [m]
    touch_force: float  # [N]
    force_setpoint: float  # [N]
    squeeze_time: float  # [s]


@dataclass(frozen=True)
class FingerReference:
    position: Array  # fingertip target in frame 7 (planar) [m]
    velocity: Array  # [m/s]
    acceleration: Array  # [m/s^2]
    approach: float  # angle of the approach axis from frame 7's x [rad]


def contact_targets(
    positions: Array, normals: Array, fingertip_radius: float, g: FingerGeometry, reach_beyond: float
) -> list[tuple[Array, float]]:
    """Each finger's fingertip target in its frame 7 (planar position [m], approach angle [rad]) from
    the plan's contact points and normals (object frame): reach_beyond [m] past the contact along the
    approach."""
    geometry = grasp_geometry(positions, normals, fingertip_radius, g)
    targets = []
    for base, tip in zip(g.base_in_palm, geometry.fingertips, strict=True):
        local = base.actInv(geometry.palm.actInv(tip))
        angle = float(np.arctan2(local.rotation[1, 0], local.rotation[0, 0]))
        targets.append((local.translation[:2] + reach_beyond * np.array([np.cos(angle), np.sin(angle)]), angle))
    return targets


class GripperReference:
    """Phase by phase, the three fingers' references and the force setpoint."""

    def __init__(self, motion: GripperMotion, geometry: FingerGeometry, targets: list[tuple[Array, float]]) -> None:
        self.motion, self.geometry, self.targets = motion, geometry, targets
        self.open_position = fk.fingertip_position(motion.open_angles, geometry)
        self.open_angle = fk.fingertip_angle(motion.open_angles, geometry)
        self.all_in_contact_since: float | None = None
        self.release_from: list[Array] | None = None
        self.last: list[Array] | None = None
        self.aborted = False

    def update(
        self, now: float, phase: Phase, phase_start: float, in_contact: list[bool]
    ) -> tuple[list[FingerReference], float]:
        """The references [m, m/s, m/s^2, rad] and the force setpoint [N] at `now` [s] in `phase` (begun
        at `phase_start` [s]), given which fingers sensed contact at the last period."""
        m, zero = self.motion, np.zeros(2)
        elapsed = now - phase_start
        if phase == Phase.ABORTED and not self.aborted:
            self.aborted, self.release_from = True, self.last
        if phase in (Phase.GRASPING, *CLOSED_PHASES):
            closing = float("inf") if phase in CLOSED_PHASES else elapsed - m.close_delay
            lam, lam_rate = blend(closing, m.close_time)
            references = [
                FingerReference(
                    lam * self.open_position + (1 - lam) * target, lam_rate * (self.open_position - target), zero, angle
                )
                for target, angle in self.targets
            ]
            setpoint = self.grip_force(now, phase, in_contact)
        elif phase == Phase.ABORTED and self.release_from is not None:
            lam, lam_rate = blend(elapsed, m.open_time)
            references = [
                FingerReference(
                    lam * start + (1 - lam) * self.open_position,
                    lam_rate * (start - self.open_position),
                    zero,
                    self.open_angle,
                )
                for start in self.release_from
            ]
            setpoint = 0.0
        else:
            references = [FingerReference(self.open_position, zero, zero, self.open_angle)] * 3
            setpoint = 0.0
        self.last = [r.position for r in references]
        return references, setpoint

    def grip_force(self, now: float, phase: Phase, in_contact: list[bool]) -> float:
        """The force setpoint [N]: the touch force until every finger is in contact, then a blend of
        squeeze_time up to force_setpoint (held from then on)."""
        m = self.motion
        if phase in CLOSED_PHASES:
            return m.force_setpoint
        if not all(in_contact):
            self.all_in_contact_since = None
            return m.touch_force
        if self.all_in_contact_since is None:
            self.all_in_contact_since = now
        lam, _ = blend(now - self.all_in_contact_since, m.squeeze_time)
        return lam * m.touch_force + (1.0 - lam) * m.force_setpoint
