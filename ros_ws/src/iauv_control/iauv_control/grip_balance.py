"""Beyond the paper: each finger's share of the grip, so that the contact forces on the object balance. Pure.

The paper's regulator (eqs 24-27) presses every finger with the same f_d. On a cylinder held by its
side that is an equilibrium only when the three contacts sit 120 degrees apart round its axis. A hand
that closes a few millimetres off the axis puts them unevenly, and equal forces then push the object
towards the widest gap, which widens it further: in a 0.30 m/s mission (seed 13) the contacts closed
141/109/108 degrees apart with the palm 5.5 mm off the axis; under the lift's loads the widest gap grew
to 156 degrees in 2 s and to 167 degrees by the end of the carry, with the palm 2 cm off the axis,
until the object tipped out of the hand (docs/results.md, "The grip's balance").

Three normal forces through the axis balance when each is proportional to the sine of the angle
between the other two (Lami's theorem). The fingertip spheres' centres, from the encoders, lie on a
circle about the object's axis, so that circle's centre gives the axis and each centre's direction
from it the contact normal, without the object's estimated pose. Each finger regulates its force
along its own approach axis (eq 27), the projection of the contact's normal force on it, so its share
is the normal force's times that projection. The largest share is 1 (that finger presses with f_d,
the others less: never more than the plan), and none falls below `floor`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from iauv_control.clik import perpendicular_basis

Array = NDArray[np.float64]


def _cross(a: Array, b: Array) -> float:
    """The z component of a x b for vectors of the plane."""
    return float(a[0] * b[1] - a[1] * b[0])


def circle_centre(points: Array) -> Array | None:
    """The centre of the circle through three points of a plane (3 x 2) [m]; None if they are
    (nearly) in line."""
    a, b, c = (np.asarray(p, dtype=float) for p in points)
    ab, ac = b - a, c - a
    det = 2.0 * _cross(ab, ac)
    ab2, ac2 = float(ab @ ab), float(ac @ ac)
    if abs(det) <= 1e-9 * max(ab2, ac2):
        return None
    offset = np.array([ac[1] * ab2 - ab[1] * ac2, ab[0] * ac2 - ac[0] * ab2]) / det
    return a + offset


def balanced_shares(tips: Array, approaches: Array, hand_axis: Array, floor: float) -> Array | None:
    """Each finger's share of the grip force (3, in [floor, 1], the largest 1).

    Args:
        tips: the three fingertip spheres' centres [m], in one frame (the palm's), 3 x 3.
        approaches: each finger's unit approach axis (eq 27's force direction) in that frame, 3 x 3.
        hand_axis: the hand's axis (the object's axis, for a cylinder held by its side), unit.
        floor: the least share [-], in [0, 1].

    Returns None (press evenly) when the contacts do not enclose the axis (a gap of 180 degrees or
    more: no set of pushing forces balances) or a finger's approach is nearly across its contact's
    normal (its force would say little about the normal force).
    """
    axis = np.asarray(hand_axis, dtype=float)
    plane = perpendicular_basis(axis / np.linalg.norm(axis))  # 2 x 3: the plane normal to the axis
    points = np.asarray(tips, dtype=float) @ plane.T
    centre = circle_centre(points)
    if centre is None:
        return None
    outward = points - centre
    outward /= np.linalg.norm(outward, axis=1, keepdims=True)
    # Lami: each normal force is proportional to the sine of the angle between the other two normals
    sines = np.array([_cross(outward[(i + 1) % 3], outward[(i + 2) % 3]) for i in range(3)])
    if not (np.all(sines > 1e-6) or np.all(sines < -1e-6)):
        return None
    normal_force = np.abs(sines)
    along = np.einsum("ij,ij->i", -outward @ plane, np.asarray(approaches, dtype=float))
    if np.any(along < 0.5):
        return None
    shares = normal_force * along
    return np.clip(shares / shares.max(), floor, 1.0)
