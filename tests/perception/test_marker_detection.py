"""Marker detection on synthetic images: identities by hue, sub-pixel centroids, touching markers."""

from __future__ import annotations

import cv2
import numpy as np

from iauv_perception.marker_detection import detect_markers, hue_lookup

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
