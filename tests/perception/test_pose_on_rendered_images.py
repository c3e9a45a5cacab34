"""POSIT on images rendered by the simulator's camera, against the true pose (issue: "on rendered images
from the simulator, the estimate against ground truth, with the error you measure")."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from iauv_perception.pose_estimation import MarkerModel, estimate_pose
from iauv_sim.sensors.camera import CameraRenderer, intrinsics
from tests.support.camera_views import camera_poses, scene
from tests.support.configuration import object_model, simulator


@pytest.mark.parametrize("pixel_noise", [0.0, 3.0])
def test_pose_from_rendered_images_is_within_a_centimetre_and_a_few_degrees(pixel_noise: float) -> None:
    obj = object_model()
    config = simulator().sensors.camera.model_copy(update={"pixel_noise_sigma": pixel_noise})
    renderer = CameraRenderer(config, obj.markers)
    markers = MarkerModel(list(obj.markers.names), list(obj.markers.hues), obj.markers.position_array)
    rng = np.random.default_rng(3)
    position_errors, angle_errors, failures = [], [], 0
    for camera_pose in camera_poses(rng, 60):
        image = renderer.render(scene(obj, camera_pose, np.eye(4)), rng)
        estimate, _, _ = estimate_pose(image, intrinsics(config), markers)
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
