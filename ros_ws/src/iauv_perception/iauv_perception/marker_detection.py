"""Finding the object's markers in a camera image: image points with their identities. Pure (OpenCV).

Each marker is a disk of its own hue (the layout of config/object.yaml). A pixel belongs to a marker
when its hue is within `hue_tolerance` of the marker's and it is saturated and bright; the marker's
image point is the centroid (sub-pixel, from the image moments) of its largest blob near the cluster
of all markers' largest blobs, among the blobs that do not touch the image's border. A blob on the
border is no marker's image point: a marker cut by the border would give a shifted centroid, and in
murky water the far floor and the water itself, tinted towards the water's colour, take a marker's
hue over a region that spans the image. A blob far from the others is a patch of that floor, not a
marker of the one small object.

A lookup table turns each pixel's hue into the index of the marker whose hue window holds it (the
nearest, should two windows overlap); each marker's pixels are then labelled on their bounding box
only. Each marker is labelled on its own: the anti-aliased rim of one disk can take the hue of
another marker, and one labelling of all markers together would merge the two.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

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
    minimum_saturation: int = 180  # the values of config/perception.yaml, with their reasons there
    minimum_value: int = 105
    minimum_area: float = 4.0  # [px^2]


DEFAULT_CONFIG = DetectorConfig()  # frozen: safe as a shared default
MINIMUM_REACH = 20.0  # [px] a marker's blob this near the markers' cluster is on the object, whatever the spread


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
    candidates = {name: blobs(cv2.compare(identity, index + 1, cv2.CMP_EQ), config) for index, name in enumerate(names)}
    largest = {
        name: replace(max(found, key=lambda m: m.area), name=name) for name, found in candidates.items() if found
    }
    if len(largest) < 3:  # too few for a cluster to tell the object from the floor
        return list(largest.values())
    return on_the_object(candidates, largest)


def blobs(mask: NDArray[np.uint8], config: DetectorConfig) -> list[DetectedMarker]:
    """The connected blobs of one marker's mask that could be its image: at least `minimum_area`, not
    touching the image's border (name left empty)."""
    points = cv2.findNonZero(mask)
    if points is None:
        return []
    height, width = mask.shape
    x, y, w, h = cv2.boundingRect(points)
    _, _, stats, centroids = cv2.connectedComponentsWithStats(mask[y : y + h, x : x + w], connectivity=8)
    found = []
    for (left, top, span_x, span_y, area), (u, v) in zip(stats[1:], centroids[1:], strict=True):
        inside = x + left > 0 and y + top > 0 and x + left + span_x < width and y + top + span_y < height
        if inside and area >= config.minimum_area:
            found.append(DetectedMarker("", x + float(u), y + float(v), float(area)))
    return found


def on_the_object(
    candidates: dict[str, list[DetectedMarker]], largest: dict[str, DetectedMarker]
) -> list[DetectedMarker]:
    """Each marker's largest blob near the markers' cluster (the median of their largest blobs), none if
    it has no blob there: the markers lie on one small object, while a tinted patch of floor that takes a
    marker's hue may lie anywhere. Near: within four times the largest blobs' median distance from the
    cluster, and at least MINIMUM_REACH."""
    centre = np.median([[m.u, m.v] for m in largest.values()], axis=0)

    def distance(m: DetectedMarker) -> float:
        return float(np.hypot(m.u - centre[0], m.v - centre[1]))

    reach = max(4.0 * float(np.median([distance(m) for m in largest.values()])), MINIMUM_REACH)
    found = []
    for name, blobs_of_marker in candidates.items():
        near = [m for m in blobs_of_marker if distance(m) <= reach]
        if near:
            found.append(replace(max(near, key=lambda b: b.area), name=name))
    return found
