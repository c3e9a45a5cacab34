"""iauv_control.grip_balance: the fingers' shares of the grip that balance the contact forces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_control.grip_balance import balanced_shares, circle_centre

AXIS = np.array([1.0, 0.0, 0.0])  # the hand's axis, as in the palm frame
TIP_CIRCLE = 0.031  # [m] object radius + fingertip radius


def tips_at(angles_deg: list[float], centre: tuple[float, float] = (0.0, 0.0), height: float = 0.05) -> np.ndarray:
    """Fingertip centres round an object whose axis is along x through (y, z) = centre."""
    radians = np.radians(angles_deg)
    return np.column_stack(
        [
            np.full(len(radians), height),
            centre[0] + TIP_CIRCLE * np.cos(radians),
            centre[1] + TIP_CIRCLE * np.sin(radians),
        ]
    )


def radial_approaches(tips: np.ndarray) -> np.ndarray:
    """Each finger pushing towards the hand's axis (the palm's), as the fingers' planes hold it."""
    inward = -tips.copy()
    inward[:, 0] = 0.0
    return inward / np.linalg.norm(inward, axis=1, keepdims=True)


def normal_forces(tips: np.ndarray, approaches: np.ndarray, shares: np.ndarray) -> np.ndarray:
    """The contact normal forces (on the object, in the plane) that the regulated shares make: each
    finger's force along its approach is share, the projection of the normal force on it."""
    centre = circle_centre(tips[:, 1:])
    assert centre is not None
    inward = -(tips[:, 1:] - centre)
    inward /= np.linalg.norm(inward, axis=1, keepdims=True)
    along = np.einsum("ij,ij->i", inward, approaches[:, 1:])
    return (shares / along)[:, None] * inward


def test_circle_centre_finds_the_centre_and_refuses_points_in_line() -> None:
    centre = np.array([0.012, -0.004])
    points = np.array([centre + 0.03 * np.array([math.cos(a), math.sin(a)]) for a in (0.3, 2.1, 4.0)])
    found = circle_centre(points)
    assert found is not None
    np.testing.assert_allclose(found, centre, atol=1e-12)
    assert circle_centre(np.array([[0.0, 0.0], [0.01, 0.01], [0.02, 0.02]])) is None


def test_contacts_120_degrees_apart_press_evenly() -> None:
    tips = tips_at([0.0, 120.0, 240.0])
    shares = balanced_shares(tips, radial_approaches(tips), AXIS, 0.5)
    assert shares is not None
    np.testing.assert_allclose(shares, 1.0, atol=1e-12)


def test_a_hand_off_the_axis_gets_shares_whose_contact_forces_sum_to_zero() -> None:
    # The palm 5.5 mm off the object's axis, contacts 141/109/110 degrees apart (seed 13 at 0.30 m/s).
    tips = tips_at([0.0, 141.0, 250.0], centre=(0.0045, -0.0032))
    approaches = radial_approaches(tips)
    shares = balanced_shares(tips, approaches, AXIS, 0.0)
    assert shares is not None
    assert shares.max() == pytest.approx(1.0)
    forces = normal_forces(tips, approaches, shares)
    np.testing.assert_allclose(forces.sum(axis=0), 0.0, atol=1e-12 * np.abs(forces).max())
    # the finger across the widest gap (between the first and the second) presses least
    assert int(np.argmin(shares)) == 2
    # equal shares would push the object towards that gap: their sum points away from finger 3
    even = normal_forces(tips, approaches, np.ones(3)).sum(axis=0)
    centre = circle_centre(tips[:, 1:])
    assert centre is not None
    towards_finger_3 = (tips[2, 1:] - centre) / np.linalg.norm(tips[2, 1:] - centre)
    assert even @ towards_finger_3 < -0.1


def test_no_share_falls_below_the_floor() -> None:
    tips = tips_at([0.0, 160.0, 260.0])
    free = balanced_shares(tips, radial_approaches(tips), AXIS, 0.0)
    floored = balanced_shares(tips, radial_approaches(tips), AXIS, 0.5)
    assert free is not None and floored is not None
    assert free.min() < 0.5
    assert floored.min() == pytest.approx(0.5)
    np.testing.assert_allclose(floored[free >= 0.5], free[free >= 0.5])


def test_contacts_that_leave_a_half_of_the_object_free_press_evenly() -> None:
    tips = tips_at([0.0, 60.0, 150.0])  # a gap of 210 degrees: pushing forces cannot balance
    assert balanced_shares(tips, radial_approaches(tips), AXIS, 0.5) is None


def test_an_approach_across_its_contact_normal_presses_evenly() -> None:
    tips = tips_at([0.0, 120.0, 240.0])
    approaches = radial_approaches(tips)
    approaches[1] = np.array([0.0, -approaches[1, 2], approaches[1, 1]])  # tangential
    assert balanced_shares(tips, approaches, AXIS, 0.5) is None
