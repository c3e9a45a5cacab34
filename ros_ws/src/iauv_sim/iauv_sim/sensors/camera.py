"""The eye-in-hand camera: the paper's pinhole model (section "Camera modelling") rendering the true scene.

Scene: water, the sea floor (textured plane), the cylindrical object with its coloured markers, and the
fingers (phalanges and tips) in front of the lens. Faces turned away from the camera are not drawn and
markers are drawn only on faces that face the camera, which for a convex object is exactly its
self-occlusion; everything is painted back to front. Optional per-channel Beer-Lambert attenuation
towards the water colour and Gaussian pixel noise. Output rgb8. Pure (numpy, OpenCV).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from iauv_common.object_model import MarkerLayout
from numpy.typing import NDArray

from iauv_sim.config import BACKGROUND_SCALE, Camera

Array = NDArray[np.float64]
SUBPIXEL_BITS = 4  # OpenCV fixed-point drawing: 1/16 px
SUBPIXEL = float(1 << SUBPIXEL_BITS)
RIM_POINTS = 64
MARKER_POINTS = 32
NEAR = 0.01  # [m] nearest drawable depth
LIGHT = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])  # sunlight from above, world


def intrinsics(config: Camera) -> Array:
    """K of the ideal pinhole [px]."""
    f = config.focal_length
    cx, cy = config.principal_point
    return np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Scene:
    """What the camera sees, in world (z up)."""

    camera_pose: Array  # 4x4 world placement of camera_optical
    floor_z: float
    object_pose: Array  # 4x4 world placement of the object (z = axis)
    object_radius: float
    object_half_length: float
    fingers: list[tuple[Array, Array, Array]]  # (base, middle, tip) of each finger, world [m]
    phalanx_radius: float
    fingertip_radius: float


def marker_colour(hue: int) -> tuple[int, int, int]:
    """Fully saturated RGB of an OpenCV hue (0-179)."""
    hsv = np.uint8([[[hue, 255, 235]]])
    r, g, b = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0, 0]
    return int(r), int(g), int(b)


class CameraRenderer:
    """Renders rgb8 images of a Scene for one camera configuration."""

    def __init__(self, config: Camera, markers: MarkerLayout) -> None:
        self.config = config
        self.markers = markers
        self.k = intrinsics(config)
        small_w, small_h = config.width // BACKGROUND_SCALE, config.height // BACKGROUND_SCALE
        # Rays of the low-resolution background through the centres of its pixels, camera frame.
        scale = BACKGROUND_SCALE
        u = (np.arange(small_w) + 0.5) * scale - 0.5
        v = (np.arange(small_h) + 0.5) * scale - 0.5
        uu, vv = np.meshgrid(u, v)
        cx, cy = config.principal_point
        f = config.focal_length
        self.rays = np.stack([(uu - cx) / f, (vv - cy) / f, np.ones_like(uu)], axis=-1).reshape(-1, 3)
        self.small_shape = (small_h, small_w)
        self.marker_colours = [marker_colour(h) for h in markers.hues]
        angles = np.linspace(0.0, 2.0 * math.pi, RIM_POINTS, endpoint=False)
        self.rim = np.stack([np.cos(angles), np.sin(angles)], axis=1)
        marker_angles = np.linspace(0.0, 2.0 * math.pi, MARKER_POINTS, endpoint=False)
        self.marker_circle = np.stack([np.cos(marker_angles), np.sin(marker_angles)], axis=1)

    # -- projection ------------------------------------------------------------------------------
    @staticmethod
    def to_camera(camera_pose: Array, points: Array) -> Array:
        rotation, origin = camera_pose[:3, :3], camera_pose[:3, 3]
        return (points - origin) @ rotation

    def project(self, camera_points: Array) -> Array:
        """Pixel coordinates (u, v) of points in the camera frame (z > 0)."""
        f = self.config.focal_length
        cx, cy = self.config.principal_point
        return np.stack(
            [f * camera_points[:, 0] / camera_points[:, 2] + cx, f * camera_points[:, 1] / camera_points[:, 2] + cy],
            axis=1,
        )

    def attenuate(self, colour: tuple[float, float, float], distance: float) -> tuple[int, int, int]:
        if not self.config.attenuation:
            return tuple(int(round(c)) for c in colour)
        out = []
        for c, k, w in zip(colour, self.config.attenuation_coefficients, self.config.water_colour, strict=True):
            transmission = math.exp(-k * distance)
            out.append(int(round(c * transmission + w * (1.0 - transmission))))
        return tuple(out)

    @staticmethod
    def fixed_point(pixels: Array) -> NDArray[np.int32]:
        return np.round(pixels * SUBPIXEL).astype(np.int32).reshape(-1, 1, 2)

    # -- layers ----------------------------------------------------------------------------------
    def background(self, scene: Scene) -> NDArray[np.uint8]:
        """Water and sea floor at 1/BACKGROUND_SCALE resolution, upscaled. Each direction's components
        are contiguous rows and the floor's hits an index, so that each step is one pass over the rays."""
        rotation, origin = scene.camera_pose[:3, :3], scene.camera_pose[:3, 3]
        dx, dy, dz = np.ascontiguousarray((self.rays @ rotation.T).T)
        water = np.asarray(self.config.water_colour, dtype=float)
        # Water: brighter towards the surface.
        norm = np.sqrt(dx * dx + dy * dy + dz * dz)
        colour = np.outer(0.55 + 0.45 * np.clip(dz / norm, -1.0, 1.0), water)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (scene.floor_z - origin[2]) / dz
        hits = np.flatnonzero((dz < -1e-9) & (t > 0.0))
        if len(hits):
            t_hit = t[hits]
            x, y = origin[0] + dx[hits] * t_hit, origin[1] + dy[hits] * t_hit
            checker = (np.floor(x / 0.1) + np.floor(y / 0.1)) % 2
            sand = np.outer(0.8 + 0.12 * checker, [186.0, 168.0, 120.0])
            if self.config.attenuation:
                transmission = np.exp(-np.outer(t_hit * norm[hits], self.config.attenuation_coefficients))
                sand = sand * transmission + water * (1.0 - transmission)
            colour[hits] = sand
        small = np.clip(colour, 0, 255, out=colour).astype(np.uint8).reshape(*self.small_shape, 3)
        return cv2.resize(small, (self.config.width, self.config.height), interpolation=cv2.INTER_LINEAR)

    def draw_object(self, image: NDArray[np.uint8], scene: Scene) -> None:
        pose = scene.object_pose
        rotation, centre = pose[:3, :3], pose[:3, 3]
        camera_origin = scene.camera_pose[:3, 3]
        r, h = scene.object_radius, scene.object_half_length
        local_rim = np.column_stack([r * self.rim, np.zeros(RIM_POINTS)])
        rims = [centre + (local_rim + [0.0, 0.0, side * h]) @ rotation.T for side in (1.0, -1.0)]
        camera_rims = [self.to_camera(scene.camera_pose, rim) for rim in rims]
        if min(float(c[:, 2].min()) for c in camera_rims) < NEAR:
            return
        distance = float(np.linalg.norm(centre - camera_origin))
        hull = cv2.convexHull(self.fixed_point(np.vstack([self.project(c) for c in camera_rims])))
        axis = rotation[:, 2]
        view = camera_origin - centre
        side_normal = view - axis * float(view @ axis)
        side_normal /= max(float(np.linalg.norm(side_normal)), 1e-12)
        lateral = 60.0 + 120.0 * max(0.0, float(side_normal @ LIGHT))
        cv2.fillConvexPoly(
            image, hull, self.attenuate((lateral, lateral, lateral * 1.05), distance), cv2.LINE_AA, SUBPIXEL_BITS
        )
        for side, camera_rim in zip((1.0, -1.0), camera_rims, strict=True):
            normal = side * axis
            if float(normal @ (camera_origin - (centre + side * h * axis))) <= 0.0:
                continue
            face = 70.0 + 130.0 * max(0.0, float(normal @ LIGHT))
            cv2.fillConvexPoly(
                image,
                self.fixed_point(self.project(camera_rim)),
                self.attenuate((face, face, face), distance),
                cv2.LINE_AA,
                SUBPIXEL_BITS,
            )
        self.draw_markers(image, scene, distance)

    def draw_markers(self, image: NDArray[np.uint8], scene: Scene, distance: float) -> None:
        pose = scene.object_pose
        rotation, centre = pose[:3, :3], pose[:3, 3]
        camera_origin = scene.camera_pose[:3, 3]
        m = self.markers
        for position, normal, colour in zip(m.position_array, m.normal_array, self.marker_colours, strict=True):
            world = centre + rotation @ position
            world_normal = rotation @ normal
            if float(world_normal @ (camera_origin - world)) <= 0.0:
                continue  # on a face turned away from the camera
            tangent = np.cross(world_normal, [0.0, 0.0, 1.0] if abs(world_normal[2]) < 0.9 else [1.0, 0.0, 0.0])
            tangent /= np.linalg.norm(tangent)
            bitangent = np.cross(world_normal, tangent)
            circle = world + m.radius * (
                np.outer(self.marker_circle[:, 0], tangent) + np.outer(self.marker_circle[:, 1], bitangent)
            )
            camera_circle = self.to_camera(scene.camera_pose, circle)
            if float(camera_circle[:, 2].min()) < NEAR:
                continue
            cv2.fillPoly(
                image,
                [self.fixed_point(self.project(camera_circle))],
                self.attenuate(colour, distance),
                cv2.LINE_8,
                SUBPIXEL_BITS,
            )

    def draw_finger(self, image: NDArray[np.uint8], scene: Scene, finger: tuple[Array, Array, Array]) -> None:
        points = self.to_camera(scene.camera_pose, np.vstack(finger))
        if float(points[:, 2].min()) < NEAR:
            return
        pixels = self.project(points)
        f = self.config.focal_length
        depth = float(points[:, 2].mean())
        colour = self.attenuate((40.0, 40.0, 45.0), depth)
        thickness = max(1, int(round(2.0 * scene.phalanx_radius * f / depth)))
        for a, b in ((0, 1), (1, 2)):
            cv2.line(
                image,
                tuple(self.fixed_point(pixels[a])[0, 0]),
                tuple(self.fixed_point(pixels[b])[0, 0]),
                colour,
                thickness,
                cv2.LINE_AA,
                SUBPIXEL_BITS,
            )
        radius = int(round(scene.fingertip_radius * f / float(points[2, 2]) * SUBPIXEL))
        cv2.circle(
            image,
            tuple(self.fixed_point(pixels[2])[0, 0]),
            max(radius, 1),
            (60, 60, 65),
            -1,
            cv2.LINE_AA,
            SUBPIXEL_BITS,
        )

    def render(self, scene: Scene, rng: np.random.Generator) -> NDArray[np.uint8]:
        """An rgb8 image (height x width x 3) of the scene."""
        image = self.background(scene)
        camera_origin = scene.camera_pose[:3, 3]
        object_distance = float(np.linalg.norm(scene.object_pose[:3, 3] - camera_origin))
        layers: list[tuple[float, int]] = [(object_distance, -1)]
        layers += [(float(np.linalg.norm(np.mean(f, axis=0) - camera_origin)), k) for k, f in enumerate(scene.fingers)]
        for _, index in sorted(layers, reverse=True):  # far to near
            if index < 0:
                self.draw_object(image, scene)
            else:
                self.draw_finger(image, scene, scene.fingers[index])
        if self.config.pixel_noise_sigma > 0.0:
            cv2.setRNGSeed(int(rng.integers(0, 2**31 - 1)))
            noise = np.empty(image.shape, dtype=np.int16)
            cv2.randn(noise.reshape(image.shape[0], -1), 0.0, self.config.pixel_noise_sigma)  # one channel: every value
            image = cv2.add(image, noise, dtype=cv2.CV_8U)  # saturated: clip(image + noise, 0, 255), in one pass
        return image
