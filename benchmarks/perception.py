"""Perception speed: POSIT alone, image -> pose per frame at 640x480, and grasp planning.

Targets (issue): image -> pose <= 5 ms per frame at 640x480; planning on the paper's 1325-point
cylinder <= 20 ms. Images are rendered by the simulator's camera from views of the tracking phase.
"""

from __future__ import annotations

import time

import numpy as np

from iauv_perception.grasp_planner import PlannerConfig, plan_grasp
from iauv_perception.marker_detection import detect_markers
from iauv_perception.pose_estimation import MarkerModel, estimate_pose
from iauv_perception.posit import posit
from iauv_perception.surfaces import cylinder
from iauv_sim.parameters import load_config
from iauv_sim.physics.model import object_description
from iauv_sim.sensors.camera import CameraRenderer, MarkerLayout, parse_camera_config
from tests.perception.test_pose_on_rendered_images import camera_poses
from tests.sim.test_camera import scene


def timed(function: object, repeats: int) -> list[float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times


def run() -> dict[str, float]:
    obj = object_description(load_config("object")["object"])
    config = parse_camera_config(load_config("scenario")["sensors"]["camera"])
    renderer = CameraRenderer(
        config, MarkerLayout(obj.marker_positions, obj.marker_normals, obj.marker_hues, obj.marker_radius)
    )
    markers = MarkerModel(list(obj.marker_names), list(obj.marker_hues), np.asarray(obj.marker_positions))
    k = config.intrinsics()
    rng = np.random.default_rng(0)
    images = [renderer.render(scene(obj, pose, np.eye(4)), rng) for pose in camera_poses(rng, 40)]
    for image in images[:3]:  # warm-up (OpenCV allocations)
        estimate_pose(image, k, markers)
    frame = [t for image in images for t in timed(lambda image=image: estimate_pose(image, k, markers), 5)]
    detection = [
        t for image in images for t in timed(lambda image=image: detect_markers(image, markers.names, markers.hues), 5)
    ]

    points = np.asarray(obj.marker_positions)
    rotation, translation = np.eye(3), np.array([0.01, -0.02, 0.4])
    camera = points @ rotation.T + translation
    normalised = camera[:, :2] / camera[:, 2:3]
    posit_times = timed(lambda: posit(points, normalised), 2000)

    surface = cylinder(0.025, 0.06)
    initial = np.array([[0.025, 0.0, 0.02], [0.0, 0.025, -0.01], [-0.02, -0.015, 0.005]])
    plan_grasp(surface, initial, config=PlannerConfig())
    planning = timed(lambda: plan_grasp(surface, initial, config=PlannerConfig()), 50)
    ms = 1e3
    return {
        "POSIT alone, 8 points, median [ms]": float(np.median(posit_times) * ms),
        "marker detection 640x480, median [ms]": float(np.median(detection) * ms),
        "image -> pose 640x480, median [ms]": float(np.median(frame) * ms),
        "image -> pose 640x480, p99 [ms]": float(np.percentile(frame, 99) * ms),
        f"grasp planning, {len(surface.points)}-point cylinder, median [ms]": float(np.median(planning) * ms),
        "grasp planning, max [ms]": float(np.max(planning) * ms),
    }
