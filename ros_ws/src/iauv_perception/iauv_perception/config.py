"""Perception's parameter schemas: the navigation filter (config/navigation.yaml), the pose
estimation's detector and the grasp planner (config/perception.yaml), with the object of iauv_common
(config/object.yaml). Pure; docs/parameters.md is generated from them."""

from __future__ import annotations

import math

from iauv_common.object_model import ObjectModel
from iauv_common.validation import Schema, field

from iauv_perception.marker_detection import DetectorConfig


class Navigation(Schema):
    datum_latitude: float = field("latitude of the world origin", "deg", ge=-90.0, le=90.0)
    datum_longitude: float = field("longitude of the world origin", "deg", ge=-180.0, le=180.0)
    world_origin_depth: float = field("depth of the world origin (the vehicle's initial CG)", "m", ge=0.0)
    water_density: float = field("for depth from pressure", "kg/m^3", gt=0.0)
    gravity: float = field("for depth from pressure and the strapdown prediction", "m/s^2", gt=0.0)
    atmospheric_pressure: float = field("pressure at the surface", "Pa", gt=0.0)
    imu_rate: float = field("IMU sample rate, to turn per-sample sigmas into densities", "Hz", gt=0.0)
    accel_noise: float = field("accelerometer white noise per sample", "m/s^2", gt=0.0)
    gyro_noise: float = field("gyro white noise per sample", "rad/s", gt=0.0)
    accel_bias_walk: float = field("allowed drift of the accelerometer bias", "m/s^2/sqrt(s)", ge=0.0)
    gyro_bias_walk: float = field("allowed drift of the gyro bias", "rad/s/sqrt(s)", ge=0.0)
    orientation_sigma: float = field("IMU orientation output", "rad", gt=0.0)
    dvl_sigma: float = field("DVL velocity", "m/s", gt=0.0)
    depth_sigma: float = field("pressure sensor depth", "m", gt=0.0)
    gps_sigma: float = field("GPS horizontal position per axis", "m", gt=0.0)
    initial_position_sigma: float = field("the vehicle starts at the world origin (its definition)", "m", gt=0.0)
    initial_velocity_sigma: float = field("the vehicle starts at rest", "m/s", gt=0.0)
    reopen_after: int = field("the n-th gate failure in a row of one sensor is fused anyway", ge=1)


class NavigationParameters(Navigation):
    """What the navigation node declares: config/navigation.yaml."""


class Detector(Schema):
    hue_tolerance: int = field("a pixel belongs to a marker within this hue distance", "OpenCV hue", ge=0, le=89)
    minimum_saturation: int = field("paler pixels are no marker", ge=0, le=255)
    minimum_value: int = field("darker pixels are no marker", ge=0, le=255)
    minimum_area: float = field("smaller blobs are no marker", "px^2", ge=0.0)
    minimum_markers: int = field("fewer markers give no pose (POSIT needs four non-coplanar)", ge=4)
    pixel_sigma_floor: float = field("smallest image-point sigma for the pose covariance", "px", gt=0.0)

    def detector_config(self) -> DetectorConfig:
        """The marker detector's settings (iauv_perception.marker_detection)."""
        return DetectorConfig(self.hue_tolerance, self.minimum_saturation, self.minimum_value, self.minimum_area)


class Planner(Schema):
    cylinder_around: int = field("points around the cylinder", ge=3)
    cylinder_along: int = field("rings along the cylinder", ge=2)
    cylinder_cap_points: int = field("points on each base", ge=0)
    sphere_points: int = field("points on the sphere", ge=10)
    k_cm: float = field("k_cm of eq 41", "N/m", ge=0.0)
    k_a: float = field("k_a of eq 41", "N", ge=0.0)
    k_e: float = field("k_e of eq 41", "N/rad", ge=0.0)
    k_beta: float = field("k_beta of eq 41", "N/rad", ge=0.0)
    threshold: float = field("alpha: a candidate whose tangential virtual force is below it stays", "N", gt=0.0)
    max_iterations: int = field("iteration cap", ge=1)
    safety_distance: float = field("distance kept from the surface during the iterations", "m", ge=0.0)
    direction_cone: float = field("a step may deviate this much from the tangential force", "rad", gt=0.0, le=math.pi)
    initial_candidates: list[float] = field(
        "three initial candidates, flattened [x, y, z], object frame", "m", min_length=9, max_length=9
    )


class PoseEstimationParameters(Schema):
    """What the pose-estimation node declares: `detector` of perception.yaml and object.yaml."""

    detector: Detector
    object: ObjectModel


class GraspPlannerParameters(Schema):
    """What the grasp planner declares: `planner` of perception.yaml and object.yaml."""

    planner: Planner
    object: ObjectModel
