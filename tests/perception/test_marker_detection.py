"""Marker detection on synthetic images: identities by hue, sub-pixel centroids, touching markers."""

from __future__ import annotations

import cv2
import numpy as np

from iauv_perception.marker_detection import DEFAULT_CONFIG, detect_markers, hue_lookup
from iauv_sim.sensors.camera import CameraRenderer
from tests.support.camera_views import look_at, scene
from tests.support.configuration import detector, object_model, simulator

NAMES, HUES = ["a", "b", "c"], [0, 30, 120]


def image_with(disks: list[tuple[int, tuple[float, float], int]]) -> np.ndarray:
    """Disks (hue, centre, radius) on a dull grey background, drawn in HSV with sub-pixel centres and hard
    edges (so centroids are exact to about 0.2 px)."""
    hsv = np.full((120, 160, 3), (0, 0, 90), np.uint8)
    for hue, (u, v), radius in disks:
        cv2.circle(hsv, (round(u * 16), round(v * 16)), radius * 16, (hue, 230, 230), -1, cv2.LINE_8, shift=4)
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)


def test_each_marker_is_found_at_its_centre() -> None:
    found = {
        m.name: m for m in detect_markers(image_with([(0, (40.25, 60.5), 8), (120, (110.0, 30.75), 6)]), NAMES, HUES)
    }
    assert set(found) == {"a", "c"}
    assert abs(found["a"].u - 40.25) < 0.3 and abs(found["a"].v - 60.5) < 0.3
    assert abs(found["c"].u - 110.0) < 0.3 and abs(found["c"].v - 30.75) < 0.3


def test_touching_markers_of_different_hues_keep_their_own_centroids() -> None:
    """An anti-aliased rim can take another marker's hue; two touching disks must not merge."""
    image = image_with([(0, (60.0, 60.0), 10), (30, (80.0, 60.0), 10)])
    found = {m.name: m for m in detect_markers(image, NAMES, HUES)}
    assert abs(found["a"].u - 60.0) < 0.5 and abs(found["b"].u - 80.0) < 0.5  # merged: both near 70


def test_hue_windows_are_circular_and_the_nearest_marker_wins() -> None:
    table = hue_lookup([2, 12], tolerance=8)
    assert table[178] == 1 and table[6] == 1 and table[8] == 2 and table[25] == 0


def test_a_region_of_a_markers_hue_on_the_image_border_is_no_marker() -> None:
    """In murky water the far floor takes a marker's hue over a region that reaches the border: the
    marker is the blob inside the image, however much larger the region is."""
    image = cv2.cvtColor(image_with([(30, (80.0, 60.0), 5)]), cv2.COLOR_RGB2HSV)
    image[:25, :] = (30, 230, 230)  # the far floor, tinted, across the top of the view
    found = {m.name: m for m in detect_markers(cv2.cvtColor(image, cv2.COLOR_HSV2RGB), NAMES, HUES)}
    assert abs(found["b"].u - 80.0) < 0.3 and abs(found["b"].v - 60.0) < 0.3


def test_the_default_detector_is_the_one_the_node_is_configured_with() -> None:
    assert detector().detector_config() == DEFAULT_CONFIG


def test_the_murky_waters_floor_and_water_are_no_markers() -> None:
    """A render with the underwater attenuation and 5 grey levels of noise, 1.4 m from the object:
    every marker found is a marker-sized blob where a marker is (before the thresholds of
    config/perception.yaml, the tinted floor was taken for the marker of hue 67, 4065 px^2)."""
    obj = object_model()
    config = simulator().sensors.camera.model_copy(update={"attenuation": True, "pixel_noise_sigma": 5.0})
    renderer = CameraRenderer(config, obj.markers)
    eye = 1.4 * np.array([np.cos(np.radians(50.0)), 0.0, np.sin(np.radians(50.0))])
    image = renderer.render(scene(obj, look_at(eye, np.zeros(3)), np.eye(4)), np.random.default_rng(1))
    found = detect_markers(image, list(obj.markers.names), list(obj.markers.hues), detector().detector_config())
    assert len(found) >= 4
    assert all(m.area < 40.0 for m in found)  # a 5 mm disk at 1.4 m covers about 12 px^2
    centre = np.array([config.width / 2.0, config.height / 2.0])
    assert all(np.linalg.norm([m.u, m.v] - centre) < 30.0 for m in found)  # on the object, in the middle


def test_a_larger_patch_of_a_markers_hue_far_from_the_others_is_not_taken_for_it() -> None:
    """The tinted floor may take a marker's hue anywhere in the view: the marker is its blob among the
    others, not the patch 60 px away, even when the patch is larger."""
    image = image_with([(0, (100.0, 60.0), 3), (30, (108.0, 60.0), 3), (120, (104.0, 66.0), 3), (30, (30.0, 40.0), 6)])
    found = {m.name: m for m in detect_markers(image, NAMES, HUES)}
    assert set(found) == {"a", "b", "c"}
    assert abs(found["b"].u - 108.0) < 0.3 and abs(found["b"].v - 60.0) < 0.3
