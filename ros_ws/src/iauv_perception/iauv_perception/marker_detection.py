"""Finding the object's markers in a camera image: image points with their identities. Pure (OpenCV).

Each marker is a disk of its own hue (the layout of config/object.yaml). A pixel belongs to a marker
when its hue is within `hue_tolerance` of the marker's and it is saturated and bright; the marker's
image point is the centroid of its largest connected blob (sub-pixel, from the image moments).

A lookup table turns each pixel's hue into the index of the marker whose hue window holds it (the
nearest, should two windows overlap); each marker's pixels are then labelled on their bounding box
only. Each marker is labelled on its own: the anti-aliased rim of one disk can take the hue of
another marker, and one labelling of all markers together would merge the two.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class DetectedMarker:
    name: str
    u: float  # [px] column of the centroid
    v: float  # [px] row of the centroid
    area: float  # [px^2]


@dataclass(frozen=True)
class DetectorConfig:
    hue_tolerance: int = 8  # OpenCV hue units (0-179)
    minimum_saturation: int = 120
    minimum_value: int = 60
    minimum_area: float = 4.0  # [px^2]


DEFAULT_CONFIG = DetectorConfig()  # frozen: safe as a shared default


def hue_lookup(hues: list[int], tolerance: int) -> NDArray[np.uint8]:
    """256-entry table: OpenCV hue (0-179) -> 1 + index of the marker whose window holds it, else 0."""
    table = np.zeros(256, dtype=np.uint8)
    if len(hues) > 254:
        raise ValueError("at most 254 marker hues")
    hue = np.arange(180)
    best = np.full(180, tolerance + 1)
    for index, target in enumerate(hues):
        distance = np.abs(hue - int(target))
        distance = np.minimum(distance, 180 - distance)  # hue is circular
        closer = distance < best
        table[:180][closer & (distance <= tolerance)] = index + 1
        best = np.where(closer, distance, best)
    return table


def detect_markers(
    rgb: NDArray[np.uint8], names: list[str], hues: list[int], config: DetectorConfig = DEFAULT_CONFIG
) -> list[DetectedMarker]:
    """Markers found in an rgb8 image, in the order of `names` (those not found are left out)."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError("detect_markers needs an rgb8 image (height x width x 3, uint8)")
    if len(names) != len(hues):
        raise ValueError("detect_markers needs one hue per marker name")
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    hue, saturation, value = cv2.split(hsv)
    identity = cv2.LUT(hue, hue_lookup(hues, config.hue_tolerance))
    vivid = cv2.bitwise_and(
        cv2.threshold(saturation, config.minimum_saturation - 1, 255, cv2.THRESH_BINARY)[1],
        cv2.threshold(value, config.minimum_value - 1, 255, cv2.THRESH_BINARY)[1],
    )
    identity = cv2.bitwise_and(identity, identity, mask=vivid)
    found = []
    for index, name in enumerate(names):
        mask = cv2.compare(identity, index + 1, cv2.CMP_EQ)
        points = cv2.findNonZero(mask)
        if points is None:
            continue
        x, y, w, h = cv2.boundingRect(points)
        count, _, stats, centroids = cv2.connectedComponentsWithStats(mask[y : y + h, x : x + w], connectivity=8)
        largest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        area = float(stats[largest, cv2.CC_STAT_AREA])
        if area < config.minimum_area:
            continue
        found.append(DetectedMarker(name, x + float(centroids[largest, 0]), y + float(centroids[largest, 1]), area))
    return found
