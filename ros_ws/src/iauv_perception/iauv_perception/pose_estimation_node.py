"""Pose estimation node: the object's pose in camera_optical from every camera frame (markers + POSIT).

For every image it publishes perception/object_pose (when a pose was found, with its covariance) and
then perception/status, both stamped with the image. The marker layout is the object's description
(iauv_common's config/object.yaml).

An image that comes before any camera_info waits for it (the two are separate topics, and which of
the first image and the first camera_info arrives first is the middleware's choice: estimating that
image or not made two lockstep runs with one seed differ); it is answered "no camera_info yet" if
the next image comes first, or a second (wall) passes: a camera_info lost must not hold the lockstep,
which waits for every frame's perception.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import PoseWithCovarianceStamped
from iauv_common import contract
from iauv_common.geometry import matrix_to_quaternion
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.conversions import set_pose
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import RELIABLE, SENSOR
from iauv_common.ros.spinning import run_node
from iauv_common.ros.stack_node import StackNode
from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import CameraInfo, Image

from iauv_msgs.msg import PoseEstimateStatus
from iauv_perception.config import PoseEstimationParameters
from iauv_perception.pose_estimation import MarkerModel, estimate_pose


class PoseEstimation(StackNode):
    def __init__(self, **node_options: object) -> None:
        super().__init__("pose_estimation", **node_options)
        defaults = {"detector": package_defaults("iauv_perception", "perception")["detector"]}
        config = node_config(self, PoseEstimationParameters, defaults | package_defaults("iauv_common", "object"))
        markers = config.object.markers
        self.markers = MarkerModel(list(markers.names), list(markers.hues), markers.position_array)
        d = config.detector
        self.detector = d.detector_config()
        self.minimum_markers = d.minimum_markers
        self.pixel_sigma_floor = d.pixel_sigma_floor
        self.intrinsics: np.ndarray | None = None
        self.waiting: Image | None = None  # an image that came before any camera_info
        self.give_up = self.create_timer(1.0, self.no_camera_info, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.give_up.cancel()
        self.pose_pub = self.create_publisher(PoseWithCovarianceStamped, contract.OBJECT_POSE, RELIABLE)
        self.status_pub = self.create_publisher(PoseEstimateStatus, contract.PERCEPTION_STATUS, RELIABLE)
        self.create_subscription(CameraInfo, contract.CAMERA_INFO, self.on_info, SENSOR)
        self.create_subscription(Image, contract.IMAGE, self.on_image, SENSOR)
        self.update_readiness()

    def on_info(self, message: CameraInfo) -> None:
        self.intrinsics = np.asarray(message.k, dtype=float).reshape(3, 3)
        if self.waiting is not None:
            self.give_up.cancel()
            image, self.waiting = self.waiting, None
            self.estimate(image)

    def on_image(self, message: Image) -> None:
        if self.intrinsics is None:
            self.no_camera_info()
            self.waiting = message
            self.give_up.reset()
            return
        # Off the critical path: the controllers wait for a frame's perception only at the next tick.
        self.off_path(lambda: self.estimate(message))

    def no_camera_info(self) -> None:
        """The waiting image, if any, is answered without a pose."""
        self.give_up.cancel()
        if self.waiting is not None:
            image, self.waiting = self.waiting, None
            self.status_pub.publish(PoseEstimateStatus(header=image.header, message="no camera_info yet"))

    def estimate(self, message: Image) -> None:
        status = PoseEstimateStatus(header=message.header)
        if message.encoding != "rgb8":
            status.message = f"unsupported encoding {message.encoding} (rgb8 expected)"
        else:
            pixels = np.frombuffer(message.data, dtype=np.uint8).reshape(message.height, message.width, 3)
            estimate, found, reason = estimate_pose(
                pixels, self.intrinsics, self.markers, self.detector, self.minimum_markers, self.pixel_sigma_floor
            )
            status.markers_detected = len(found)
            status.marker_ids = [m.name for m in found]
            if estimate is None:
                status.message = reason
            else:
                status.valid = True
                status.iterations = estimate.iterations
                status.reprojection_rms = estimate.reprojection_rms
                pose = PoseWithCovarianceStamped(header=message.header)
                set_pose(pose.pose.pose, estimate.translation, matrix_to_quaternion(estimate.rotation))
                pose.pose.covariance = [float(v) for v in estimate.covariance.ravel()]
                self.pose_pub.publish(pose)
        self.status_pub.publish(status)


def main(args: list[str] | None = None) -> None:
    run_node(PoseEstimation, args, "pose_estimation")
