"""visualization_msgs/MarkerArray of the scene (vehicle, arm links, fingers, object, floor, contact
forces), so that a recorded bag shows the scene in Foxglove or RViz, in the `world` frame."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point
from iauv_common import contract
from iauv_common.contract import FINGERS
from iauv_common.geometry import matrix_to_quaternion
from iauv_common.ros.conversions import point, set_pose, to_stamp
from numpy.typing import NDArray
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from iauv_sim.physics.model import Contact, IAUVModel

Array = NDArray[np.float64]
FORCE_SCALE = 0.01  # [m/N] length of a contact force arrow
X_TO_Z = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def _colour(r: float, g: float, b: float, a: float = 1.0) -> ColorRGBA:
    return ColorRGBA(r=r, g=g, b=b, a=a)


class SceneMarkers:
    """Builds the scene's MarkerArray from the model."""

    def __init__(self, model: IAUVModel, floor_z: float) -> None:
        self.model = model
        self.floor_z = floor_z
        robot = model.robot
        arm, gripper, vehicle = robot.arm, robot.gripper, robot.vehicle
        self.vehicle_size = (vehicle.length, vehicle.breadth, vehicle.height)
        self.links = []
        for k in range(1, 8):
            span = abs(arm.dh_d[k - 1])
            if k in (3, 5):
                radius, length = arm.link_radius, span
            elif k == 7:
                radius, length = arm.tube_outer_radius, span
            else:
                radius, length = arm.housing_radius, arm.housing_length
            self.links.append((f"arm_link_{k}", radius, length, 0.5 * arm.dh_d[k - 1]))
        self.hand = (gripper.hand_radius, gripper.hand_length)
        self.phalanx = (gripper.phalanx_radius, gripper.phalanx_length)
        self.tip_radius = gripper.fingertip_radius
        self._build()

    def _marker(self, namespace: str, identifier: int, kind: int, colour: ColorRGBA) -> Marker:
        marker = Marker()
        marker.header.frame_id = contract.WORLD
        marker.ns = namespace
        marker.id = identifier
        marker.type = kind
        marker.action = Marker.ADD
        marker.lifetime = Duration(sec=1)
        marker.color = colour
        marker.pose.orientation.w = 1.0
        return marker

    def _cylinder(self, namespace: str, identifier: int, radius: float, length: float, colour: ColorRGBA) -> Marker:
        marker = self._marker(namespace, identifier, Marker.CYLINDER, colour)
        marker.scale.x = marker.scale.y = 2.0 * radius
        marker.scale.z = max(length, 1e-3)
        return marker

    def _build(self) -> None:
        """The markers, built once; update() moves them."""
        steel, dark = _colour(0.6, 0.62, 0.66), _colour(0.2, 0.2, 0.22)
        vehicle = self._marker("vehicle", 0, Marker.CUBE, _colour(0.95, 0.75, 0.1, 0.9))
        vehicle.scale.x, vehicle.scale.y, vehicle.scale.z = self.vehicle_size
        # (marker, frame, axis of the cylinder in the frame, offset along it)
        self.moving: list[tuple[Marker, str, int, float]] = [(vehicle, contract.BASE_LINK, 2, 0.0)]
        for k, (link, radius, length, offset) in enumerate(self.links):
            self.moving.append((self._cylinder("arm", k, radius, length, steel), link, 2, offset))
        radius, length = self.hand
        self.moving.append((self._cylinder("hand", 0, radius, length, steel), contract.HAND, 2, 0.5 * length))
        radius, length = self.phalanx
        for f, finger in enumerate(FINGERS):
            for p in (1, 2):
                self.moving.append(
                    (
                        self._cylinder("fingers", 2 * f + p - 1, radius, length, dark),
                        f"{finger}_link_{p}",
                        0,
                        0.5 * length,
                    )
                )
            tip = self._marker("fingertips", f, Marker.SPHERE, dark)
            tip.scale.x = tip.scale.y = tip.scale.z = 2.0 * self.tip_radius
            self.moving.append((tip, contract.distal_frame(finger), 2, 0.0))
        obj = self._cylinder("object", 0, self.model.object.radius, self.model.object.length, _colour(0.55, 0.55, 0.6))
        self.moving.append((obj, contract.OBJECT, 2, 0.0))
        self.floor = self._marker("floor", 0, Marker.CUBE, _colour(0.73, 0.66, 0.47))
        self.floor.scale.x, self.floor.scale.y, self.floor.scale.z = 20.0, 20.0, 0.01
        self.arrows = self._marker("contact_forces", 0, Marker.LINE_LIST, _colour(1.0, 0.1, 0.1))
        self.arrows.scale.x = 0.003
        self.array = MarkerArray(markers=[m for m, *_ in self.moving] + [self.floor, self.arrows])
        self.frames = [frame for _, frame, _, _ in self.moving]

    def build(self, time_ns: int, contacts: list[Contact]) -> MarkerArray:
        """The scene at the model's current state, with these contacts' forces."""
        now = to_stamp(time_ns)
        placements = self.model.core.frame_placements(self.frames)
        for (marker, _, axis, offset), placement in zip(self.moving, placements, strict=True):
            rotation = placement[:3, :3]
            if axis == 0:  # the marker's cylinder lies along its z: turn z onto the frame's x
                rotation = rotation @ X_TO_Z
            set_pose(marker.pose, placement[:3, 3] + offset * placement[:3, axis], matrix_to_quaternion(rotation))
            marker.header.stamp = now
        base = placements[0]
        set_pose(self.floor.pose, np.array([base[0, 3], base[1, 3], self.floor_z - 0.005]), IDENTITY)
        self.floor.header.stamp = now
        points = []
        for contact in contacts:
            start = np.asarray(contact.point_b)
            points += [point(start), point(start + FORCE_SCALE * np.asarray(contact.force))]
        self.arrows.points = points or [Point(), Point()]
        self.arrows.color.a = 1.0 if points else 0.0
        self.arrows.header.stamp = now
        return self.array
