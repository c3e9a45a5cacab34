"""Finding the object's markers in a camera image: image points with their identities. Pure (OpenCV).

Each marker is a disk of its own hue (the layout of config/object.yaml). A pixel belongs to a marker
when its hue is within `hue_tolerance` of the marker's and it is saturated and bright; the marker's
image point is the centroid of its largest connected blob (sub-pixel, from the image moments).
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


def detect_markers(
    rgb: NDArray[np.uint8], names: list[str], hues: list[int], config: DetectorConfig = DetectorConfig()
) -> list[DetectedMarker]:
    """Markers found in an rgb8 image, in the order of `names` (those not found are left out)."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError("detect_markers needs an rgb8 image (height x width x 3, uint8)")
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    hue = hsv[:, :, 0].astype(np.int16)
    vivid = (hsv[:, :, 1] >= config.minimum_saturation) & (hsv[:, :, 2] >= config.minimum_value)
    found = []
    for name, target in zip(names, hues, strict=True):
        distance = np.abs(hue - int(target))
        distance = np.minimum(distance, 180 - distance)  # hue is circular
        mask = ((distance <= config.hue_tolerance) & vivid).astype(np.uint8)
        count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if count <= 1:
            continue
        largest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        area = float(stats[largest, cv2.CC_STAT_AREA])
        if area < config.minimum_area:
            continue
        x, y, w, h = (
            int(stats[largest, k]) for k in (cv2.CC_STAT_LEFT, cv2.CC_STAT_TOP, cv2.CC_STAT_WIDTH, cv2.CC_STAT_HEIGHT)
        )
        blob = (labels[y : y + h, x : x + w] == largest).astype(np.float64)
        moments = cv2.moments(blob, binaryImage=True)
        found.append(
            DetectedMarker(name, x + moments["m10"] / moments["m00"], y + moments["m01"] / moments["m00"], area)
        )
    return found
