"""iauv_control.object_track: the object's pose fused from the camera's estimates."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from iauv_common.contract import Phase

from iauv_control.object_track import ObjectTrack

FAR = np.diag([0.02**2] * 3 + [0.01**2] * 3)
NEAR = np.diag([0.002**2] * 3 + [0.001**2] * 3)
CAMERA = pin.SE3.Identity()


def at(x: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([x, 0.0, 0.0]))


def test_object_track_weights_estimates_by_their_covariance_and_restarts_after_rejections() -> None:
    track = ObjectTrack(position_drift=0.0, angle_drift=0.0, restart_after=3)
    track.update(0.0, CAMERA, at(1.0), FAR)
    track.update(0.1, CAMERA, at(1.01), NEAR)
    # the precise estimate dominates: weight 0.02^2 / (0.02^2 + 0.002^2) = 0.990
    assert track.pose.translation[0] == pytest.approx(1.0 + 0.01 * 0.02**2 / (0.02**2 + 0.002**2))
    for k in range(3):  # three precise estimates 5 cm away, far beyond the gate
        assert not track.update(0.2 + 0.1 * k, CAMERA, at(1.06), NEAR)
    assert track.update(0.5, CAMERA, at(1.06), NEAR)
    assert track.pose.translation[0] == pytest.approx(1.06) and track.restarts == 1


@pytest.mark.parametrize("phase", [Phase.GRASPING, Phase.LIFTING, Phase.COMPLETED])
def test_from_the_grasp_on_estimates_no_longer_move_the_track(phase: Phase) -> None:
    """One freezing rule for the arm controller and the sequencer, which share this track."""
    track = ObjectTrack(position_drift=0.01, angle_drift=0.01, restart_after=3)
    assert track.observe(0.0, Phase.POSITIONING, CAMERA, at(1.0), NEAR)
    assert not track.observe(0.1, phase, CAMERA, at(1.001), NEAR)
    assert track.pose.translation[0] == pytest.approx(1.0) and track.accepted == 1
