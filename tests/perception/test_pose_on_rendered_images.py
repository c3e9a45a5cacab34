"""POSIT on images rendered by the simulator's camera, against the true pose (issue: "on rendered images
from the simulator, the estimate against ground truth, with the error you measure")."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from iauv_perception.pose_estimation import MarkerModel, estimate_pose
from iauv_sim.parameters import load_config
from iauv_sim.physics.model import object_description
from iauv_sim.sensors.camera import CameraRenderer, MarkerLayout, parse_camera_config
from tests.sim.test_camera import look_at, scene


def camera_poses(rng: np.random.Generator, count: int) -> list[np.ndarray]:
    """Views of the tracking and positioning phases: 0.25-0.8 m away, from 20-80 degrees of elevation."""
    poses = []
    for _ in range(count):
        distance = rng.uniform(0.25, 0.8)
        elevation, azimuth = np.radians(rng.uniform(20.0, 80.0)), rng.uniform(-np.pi, np.pi)
        eye = distance * np.array(
            [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)]
        )
        poses.append(look_at(eye, rng.normal(0.0, 0.01, 3)))
    return poses


@pytest.mark.parametrize("pixel_noise", [0.0, 3.0])
def test_pose_from_rendered_images_is_within_a_centimetre_and_a_few_degrees(pixel_noise: float) -> None:
    obj = object_description(load_config("object")["object"])
    camera = load_config("scenario")["sensors"]["camera"] | {"pixel_noise_sigma": pixel_noise}
    config = parse_camera_config(camera)
    renderer = CameraRenderer(
        config, MarkerLayout(obj.marker_positions, obj.marker_normals, obj.marker_hues, obj.marker_radius)
    )
    markers = MarkerModel(list(obj.marker_names), list(obj.marker_hues), np.asarray(obj.marker_positions))
    rng = np.random.default_rng(3)
    position_errors, angle_errors, failures = [], [], 0
    for camera_pose in camera_poses(rng, 60):
        image = renderer.render(scene(obj, camera_pose, np.eye(4)), rng)
        estimate, _, _ = estimate_pose(image, config.intrinsics(), markers)
        if estimate is None:
            failures += 1
            continue
        truth_rotation = camera_pose[:3, :3].T
        truth_translation = -camera_pose[:3, :3].T @ camera_pose[:3, 3]
        position_errors.append(np.linalg.norm(estimate.translation - truth_translation))
        angle_errors.append(np.linalg.norm(pin.log3(estimate.rotation @ truth_rotation.T)))
    median_position, median_angle = np.median(position_errors), np.degrees(np.median(angle_errors))
    print(
        f"pixel noise {pixel_noise}: {len(position_errors)} poses, {failures} without; median error "
        f"{median_position * 1e3:.1f} mm, {median_angle:.2f} deg; 90th percentile "
        f"{np.percentile(position_errors, 90) * 1e3:.1f} mm"
    )
    assert failures <= 6
    assert median_position < 0.01 and median_angle < 3.0
