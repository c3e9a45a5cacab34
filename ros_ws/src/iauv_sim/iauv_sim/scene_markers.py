"""visualization_msgs/MarkerArray of the scene (vehicle, arm links, fingers, object, floor, contact
forces), so that a recorded bag shows the scene in Foxglove or RViz, in the `world` frame."""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point
from numpy.typing import NDArray
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from iauv_sim.description.urdf_builder import FINGERS
from iauv_sim.physics.model import IAUVModel
from iauv_sim.ros_messages import point, set_pose, stamp

Array = NDArray[np.float64]
FORCE_SCALE = 0.01  # [m/N] length of a contact force arrow
X_TO_Z = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def _quaternion_of(rotation: Array) -> Array:
    """(x, y, z, w) of a rotation matrix (Shepperd's method)."""
    m = rotation
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        return np.array([(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s])
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
    q = np.zeros(4)
    q[i] = 0.25 * s
    q[j] = (m[j, i] + m[i, j]) / s
    q[k] = (m[k, i] + m[i, k]) / s
    q[3] = (m[k, j] - m[j, k]) / s
    return q


def _colour(r: float, g: float, b: float, a: float = 1.0) -> ColorRGBA:
    return ColorRGBA(r=r, g=g, b=b, a=a)


class SceneMarkers:
    """Builds the scene's MarkerArray from the model."""

    def __init__(self, model: IAUVModel, floor_z: float) -> None:
        self.model = model
        self.floor_z = floor_z
        robot = model.robot
        arm, gripper = robot["arm"], robot["gripper"]
        self.vehicle_size = (robot["vehicle"]["length"], robot["vehicle"]["breadth"], robot["vehicle"]["height"])
        self.links = []
        for k in range(1, 8):
            span = abs(float(arm["dh_d"][k - 1]))
            if k in (3, 5):
                radius, length = float(arm["link_radius"]), span
            elif k == 7:
                radius, length = float(arm["tube_outer_radius"]), span
            else:
                radius, length = float(arm["housing_radius"]), float(arm["housing_length"])
            self.links.append((f"arm_link_{k}", radius, length, 0.5 * float(arm["dh_d"][k - 1])))
        self.hand = (float(gripper["hand_radius"]), float(gripper["hand_length"]))
        self.phalanx = (float(gripper["phalanx_radius"]), float(gripper["phalanx_length"]))
        self.tip_radius = float(gripper["fingertip_radius"])
        self._build()

    def _marker(self, namespace: str, identifier: int, kind: int, colour: ColorRGBA) -> Marker:
        marker = Marker()
        marker.header.frame_id = "world"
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
        self.moving: list[tuple[Marker, str, int, float]] = [(vehicle, "base_link", 2, 0.0)]
        for k, (link, radius, length, offset) in enumerate(self.links):
            self.moving.append((self._cylinder("arm", k, radius, length, steel), link, 2, offset))
        radius, length = self.hand
        self.moving.append((self._cylinder("hand", 0, radius, length, steel), "hand", 2, 0.5 * length))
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
            self.moving.append((tip, f"{finger}_distal", 2, 0.0))
        obj = self._cylinder("object", 0, self.model.object.radius, self.model.object.length, _colour(0.55, 0.55, 0.6))
        self.moving.append((obj, "object", 2, 0.0))
        self.floor = self._marker("floor", 0, Marker.CUBE, _colour(0.73, 0.66, 0.47))
        self.floor.scale.x, self.floor.scale.y, self.floor.scale.z = 20.0, 20.0, 0.01
        self.arrows = self._marker("contact_forces", 0, Marker.LINE_LIST, _colour(1.0, 0.1, 0.1))
        self.arrows.scale.x = 0.003
        self.array = MarkerArray(markers=[m for m, *_ in self.moving] + [self.floor, self.arrows])

    def build(self, time_ns: int) -> MarkerArray:
        """The scene at the model's current state."""
        model = self.model
        now = stamp(time_ns)
        for marker, frame, axis, offset in self.moving:
            placement = model.frame_placement(frame)
            rotation = placement[:3, :3]
            if axis == 0:  # the marker's cylinder lies along its z: turn z onto the frame's x
                rotation = rotation @ X_TO_Z
            set_pose(marker.pose, placement[:3, 3] + offset * placement[:3, axis], _quaternion_of(rotation))
            marker.header.stamp = now
        base = model.frame_placement("base_link")
        set_pose(self.floor.pose, np.array([base[0, 3], base[1, 3], self.floor_z - 0.005]), IDENTITY)
        self.floor.header.stamp = now
        points = []
        for contact in model.contacts():
            start = np.asarray(contact.point_b)
            points += [point(start), point(start + FORCE_SCALE * np.asarray(contact.force))]
        self.arrows.points = points or [Point(), Point()]
        self.arrows.color.a = 1.0 if points else 0.0
        self.arrows.header.stamp = now
        return self.array
