"""From a grasp plan (contact points and normals in the object frame) to fingertip and palm poses. Pure.

The fingertip frame's approach axis points into the object, opposite to the contact normal (section
"Gripper's reference trajectory generation and control"); its z axis is the finger's joint axis,
normal to the plane that holds the hand's axis and the contact normal. Fingers 1, 2, 3 sit
counter-clockwise about the palm's x axis (the hand's axis, pointing into the grasp), so the contacts
are assigned in that order. For an object symmetric about its z axis (cylinder, sphere) the plan may
be turned about that axis; turn_for_palm picks the turn that keeps the hand's roll where it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from iauv_common.robot_model import FingerGeometry
from numpy.typing import NDArray

from iauv_control.decoupling import palm_from_fingertips

Array = NDArray[np.float64]
DOWNWARD = np.array([0.0, 0.0, -1.0])  # the default approach: from above
DOWNWARD.setflags(write=False)


@dataclass(frozen=True)
class GraspGeometry:
    fingertips: list[pin.SE3]  # desired fingertip frames, object frame, fingers 1-3
    palm: pin.SE3  # palm pose from the decoupling, object frame


def rotation_z(angle: float) -> Array:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def order_contacts(positions: Array, normals: Array, axis: Array) -> tuple[Array, Array]:
    """Contacts sorted counter-clockwise about `axis` (the hand's axis), starting with the first."""
    centre = positions.mean(axis=0)
    reference = positions[0] - centre
    reference -= axis * (reference @ axis)
    other = np.cross(axis, reference)
    angles = [math.atan2((p - centre) @ other, (p - centre) @ reference) % (2.0 * math.pi) for p in positions]
    order = np.argsort(angles)
    return positions[order], normals[order]


def fingertip_poses(
    positions: Array, normals: Array, hand_axis: Array, fingertip_radius: float, g: FingerGeometry
) -> list[pin.SE3]:
    """Desired fingertip frames touching the surface at `positions` with outward `normals`.

    The frame's origin is the tip sphere's centre, r_f out along the normal; x = -normal; z = the joint
    axis, hand_axis x radial outwards (frame 7's z = x7 x y7).
    """
    poses = []
    for position, normal in zip(positions, normals, strict=True):
        normal = normal / np.linalg.norm(normal)
        radial = normal - hand_axis * (normal @ hand_axis)
        radial /= np.linalg.norm(radial)
        z = np.cross(hand_axis, radial)
        x = -normal
        x = x - z * (x @ z)
        x /= np.linalg.norm(x)
        poses.append(pin.SE3(np.column_stack([x, np.cross(z, x), z]), position + fingertip_radius * normal))
    return poses


def grasp_geometry(
    positions: Array,
    normals: Array,
    fingertip_radius: float,
    g: FingerGeometry,
    approach_axis: Array = DOWNWARD,
) -> GraspGeometry:
    """Fingertip and palm poses (object frame) for three contacts, the hand coming along approach_axis."""
    axis = np.array(approach_axis, dtype=float)  # a copy: normalised in place below
    axis /= np.linalg.norm(axis)
    ordered, ordered_normals = order_contacts(np.asarray(positions, float), np.asarray(normals, float), axis)
    tips = fingertip_poses(ordered, ordered_normals, axis, fingertip_radius, g)
    return GraspGeometry(tips, palm_from_fingertips(tips, g))


def turn_about_z(geometry: GraspGeometry, angle: float) -> GraspGeometry:
    turn = pin.SE3(rotation_z(angle), np.zeros(3))
    return GraspGeometry([turn * t for t in geometry.fingertips], turn * geometry.palm)


def turn_for_palm(geometry: GraspGeometry, palm_in_object: pin.SE3) -> float:
    """The turn about the object's z axis that brings the planned palm's y axis closest to the current
    palm's (both projected on the object's x-y plane)."""
    planned, current = geometry.palm.rotation[:, 1], palm_in_object.rotation[:, 1]
    return math.atan2(current[1], current[0]) - math.atan2(planned[1], planned[0])


def raised(pose: pin.SE3, height: float) -> pin.SE3:
    """The pose moved `height` [m] back along its own x axis (the palm's axis points into the grasp)."""
    return pin.SE3(pose.rotation, pose.translation - height * pose.rotation[:, 0])
