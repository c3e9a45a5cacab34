"""POSIT on images rendered by the simulator's camera, against the true pose (issue: "on rendered images
from the simulator, the estimate against ground truth, with the error you measure")."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import yaml
from iauv_common.object_model import ObjectModel

from iauv_perception.pose_estimation import MarkerModel, estimate_pose
from iauv_sim.config import Camera
from iauv_sim.sensors.camera import CameraRenderer, intrinsics
from iauv_tools.environment import REPO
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


def far_errors(obj: ObjectModel, camera: Camera, count: int) -> tuple[np.ndarray, int]:
    """Position errors [m] of the estimates from `count` views 1.6-2.1 m away at 10-25 degrees of
    elevation, the farthest a 0.25 m/s mission's estimates come from (seed 1: 44 of its 88 estimates
    lie 1.6-2.04 m away, seen from 11-25 degrees), and the views that gave no pose."""
    renderer = CameraRenderer(camera, obj.markers)
    markers = MarkerModel(list(obj.markers.names), list(obj.markers.hues), obj.markers.position_array)
    rng = np.random.default_rng(5)
    errors, failures = [], 0
    for camera_pose in camera_poses(rng, count, distances=(1.6, 2.1), elevations=(10.0, 25.0)):
        image = renderer.render(scene(obj, camera_pose, np.eye(4)), rng)
        estimate, _, _ = estimate_pose(image, intrinsics(camera), markers)
        if estimate is None:
            failures += 1
            continue
        errors.append(np.linalg.norm(estimate.translation + camera_pose[:3, :3].T @ camera_pose[:3, 3]))
    return np.array(errors), failures


def test_far_away_the_spread_markers_on_a_sharper_camera_cut_the_error_of_the_range() -> None:
    """Issue 15, target 6 (docs/results.md, "Better eyes"): far away the range of an estimate comes from
    the markers' spread in the image, a few pixels with the default markers and camera, so most of a
    mission's error is made there. campaigns/eyes_spread_1280x960.yaml's markers and camera (spread
    wider, 50 degrees, 1280 x 960 pixels) cut it by more than three, and every view gives a pose."""
    spec = yaml.safe_load((REPO / "campaigns" / "eyes_spread_1280x960.yaml").read_text())["config"]["parameters"]
    default, _ = far_errors(object_model(), simulator().sensors.camera, 40)
    sharp, failures = far_errors(
        object_model(**spec["object"]["object"]), simulator(sensors=spec["simulator"]["sensors"]).sensors.camera, 40
    )
    print(
        f"1.6-2.1 m: default median {np.median(default) * 1e3:.1f} mm, p95 {np.percentile(default, 95) * 1e3:.1f} mm; "
        f"spread, 1280 x 960: median {np.median(sharp) * 1e3:.1f} mm, p95 {np.percentile(sharp, 95) * 1e3:.1f} mm"
    )
    assert failures == 0
    assert np.median(sharp) < 0.006 and np.percentile(sharp, 95) < 0.015
    assert np.median(default) > 3.0 * np.median(sharp)
