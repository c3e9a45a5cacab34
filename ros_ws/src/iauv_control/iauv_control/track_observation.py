"""The object track of a controller node (iauv_control.object_track) fed from perception: each camera
frame's estimate goes to the navigation's frame through the vehicle estimate and the arm's forward
kinematics at the image's tick. Shared by the arm controller (the hand follows the object) and the
vehicle controller (its path passes the object at the arm's design distance)."""

from __future__ import annotations

import numpy as np
from iauv_common import contract
from iauv_common.ros.conversions import se3_of
from iauv_common.ros.ticked_node import Perception, PhaseState, TickedNode

from iauv_control.config import Tracking
from iauv_control.object_track import ObjectTrack


def new_track(tracking: Tracking) -> ObjectTrack:
    return ObjectTrack(tracking.position_drift, tracking.angle_drift, tracking.restart_after)


def observe(node: TickedNode, track: ObjectTrack, perception: Perception, phase: PhaseState) -> None:
    """Fuse a frame's estimate into `track` (nothing when the frame has no pose, or its tick's camera
    placement is unknown)."""
    camera = node.placement_at(perception.stamp, contract.CAMERA_OPTICAL)
    if perception.pose is None or camera is None:
        return
    covariance = np.asarray(perception.pose.pose.covariance, dtype=float).reshape(6, 6)
    track.observe(perception.stamp * 1e-9, phase.phase, camera, se3_of(perception.pose.pose.pose), covariance)
