"""The geometric decoupling algorithm (eqs 28-29, Figures 15-18): desired fingertip poses -> palm pose.

Given the desired pose of each fingertip frame, the origin of frame 8 of each finger is found by going
back along the second phalanx (frame 9 is tied to the fingertip frame by a constant rotation). With the
joint axes z_{d,i} of the thumb and of finger 2:
  z_d = z_{d,t};  x_d = z_{d,t} x z_{d,2} / |.|;  y_d = z_d x x_d                      (Figure 15)
  b = (q - p) . z_d,  a = b / cos(30 deg)     (p, q: frame 8 of the thumb and of finger 2; a is the
                                                circumradius of the triangle of equally open fingers)
  Q = q - a y_{d,2}                            (the centroid of that triangle, on the hand's axis)
  h = sqrt(r^2 - g^2),  g = |a - r_hand|       (eq 28; r: length of the first phalanx)
  X = Q - h x_d                                (eq 29)
The palm frame is (X, R_p = [x_d y_d z_d]); the arm's end effector follows through the constant
flange -> palm transform. Valid for the open (a > r_hand) and the closed (a < r_hand) hand. Pure.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from iauv_common.robot_model import FingerGeometry


def frame8_origin(tip: pin.SE3, g: FingerGeometry) -> np.ndarray:
    """Origin of frame 8 from the fingertip frame: l2 back along frame 9's x axis."""
    x9 = tip.rotation @ np.array([math.cos(-g.tip_angle), math.sin(-g.tip_angle), 0.0])
    return tip.translation - g.distal_length * x9


def palm_from_fingertips(tips: list[pin.SE3], g: FingerGeometry) -> pin.SE3:
    """The palm pose (same frame as the fingertip poses) for desired fingertip poses of fingers 1 (the
    thumb), 2 and 3; only the thumb and finger 2 are needed, as in the paper."""
    thumb, second = tips[0], tips[1]
    z_d = thumb.rotation[:, 2]
    z_2 = second.rotation[:, 2]
    x_d = np.cross(z_d, z_2)
    norm = float(np.linalg.norm(x_d))
    if norm < 1e-9:
        raise ValueError("the thumb's and finger 2's joint axes are parallel: no palm pose")
    x_d /= norm
    y_d = np.cross(z_d, x_d)
    p, q = frame8_origin(thumb, g), frame8_origin(second, g)
    a = float(np.dot(q - p, z_d)) / math.cos(math.radians(30.0))
    y_2 = np.cross(z_2, x_d)  # finger 2's radial direction (its frame 7 y axis)
    centroid = q - a * y_2
    gap = abs(a - g.hand_radius)
    if gap > g.proximal_length:
        raise ValueError("the fingertip poses are out of the fingers' reach")
    h = math.sqrt(g.proximal_length**2 - gap**2)
    return pin.SE3(np.column_stack([x_d, y_d, z_d]), centroid - h * x_d)
