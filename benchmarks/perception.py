"""Perception speed: POSIT alone, image -> pose per frame at 640x480, and grasp planning.

Targets (issue): image -> pose <= 5 ms per frame at 640x480; planning on the paper's 1325-point
cylinder <= 20 ms. Images are rendered by the simulator's camera from views of the tracking phase.
"""

from __future__ import annotations

import time

import numpy as np

from iauv_perception.grasp_planner import plan_grasp
from iauv_perception.marker_detection import detect_markers
from iauv_perception.pose_estimation import MarkerModel, estimate_pose
from iauv_perception.posit import posit
from iauv_perception.surfaces import cylinder
from iauv_sim.sensors.camera import CameraRenderer, intrinsics
from tests.support.camera_views import camera_poses, scene
from tests.support.configuration import object_model, planner, simulator


def timed(function: object, repeats: int) -> list[float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times


def run() -> dict[str, float]:
    obj = object_model()
    config = simulator().sensors.camera
    renderer = CameraRenderer(config, obj.markers)
    markers = MarkerModel(list(obj.markers.names), list(obj.markers.hues), obj.markers.position_array)
    k = intrinsics(config)
    rng = np.random.default_rng(0)
    images = [renderer.render(scene(obj, pose, np.eye(4)), rng) for pose in camera_poses(rng, 40)]
    for image in images[:3]:  # warm-up (OpenCV allocations)
        estimate_pose(image, k, markers)
    frame = [t for image in images for t in timed(lambda image=image: estimate_pose(image, k, markers), 5)]
    detection = [
        t for image in images for t in timed(lambda image=image: detect_markers(image, markers.names, markers.hues), 5)
    ]

    points = obj.markers.position_array
    rotation, translation = np.eye(3), np.array([0.01, -0.02, 0.4])
    camera = points @ rotation.T + translation
    normalised = camera[:, :2] / camera[:, 2:3]
    posit_times = timed(lambda: posit(points, normalised), 2000)

    surface = cylinder(obj.radius, obj.length)
    initial = np.array([[0.025, 0.0, 0.02], [0.0, 0.025, -0.01], [-0.02, -0.015, 0.005]])
    settings = planner()
    plan_grasp(surface, initial, settings)
    planning = timed(lambda: plan_grasp(surface, initial, settings), 50)
    ms = 1e3
    return {
        "POSIT alone, 8 points, median [ms]": float(np.median(posit_times) * ms),
        "marker detection 640x480, median [ms]": float(np.median(detection) * ms),
        "image -> pose 640x480, median [ms]": float(np.median(frame) * ms),
        "image -> pose 640x480, p99 [ms]": float(np.percentile(frame, 99) * ms),
        f"grasp planning, {len(surface.points)}-point cylinder, median [ms]": float(np.median(planning) * ms),
        "grasp planning, max [ms]": float(np.max(planning) * ms),
    }
