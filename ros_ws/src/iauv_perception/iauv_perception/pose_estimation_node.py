"""Pose estimation node: the object's pose in camera_optical from every camera frame (markers + POSIT).

For every image it publishes perception/status (with the stamp of the image), and when a pose was
found, perception/object_pose with the same stamp and its covariance. The marker layout is the
object's description (config/object.yaml), a parameter.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from geometry_msgs.msg import PoseWithCovarianceStamped
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from iauv_control.ros_support import RELIABLE, SENSOR, declare_defaults, load_defaults, run_node
from iauv_msgs.msg import PoseEstimateStatus
from iauv_perception.marker_detection import DetectorConfig
from iauv_perception.pose_estimation import MarkerModel, estimate_pose


class PoseEstimation(Node):
    def __init__(self, **node_options: object) -> None:
        super().__init__("pose_estimation", namespace="iauv", **node_options)
        obj = declare_defaults(self, load_defaults("iauv_perception", "object"))["object"]
        settings = declare_defaults(self, {"detector": load_defaults("iauv_perception", "perception")["detector"]})
        markers = obj["markers"]
        positions = np.asarray(markers["positions"], dtype=float).reshape(-1, 3)
        if not (len(markers["names"]) == len(markers["hues"]) == len(positions)) or len(positions) < 4:
            raise ValueError("object.markers needs names, hues and positions of at least four markers")
        self.markers = MarkerModel(list(markers["names"]), [int(h) for h in markers["hues"]], positions)
        d = settings["detector"]
        self.detector = DetectorConfig(
            int(d["hue_tolerance"]), int(d["minimum_saturation"]), int(d["minimum_value"]), float(d["minimum_area"])
        )
        self.minimum_markers = int(d["minimum_markers"])
        self.pixel_sigma_floor = float(d["pixel_sigma_floor"])
        self.intrinsics: np.ndarray | None = None
        self.pose_pub = self.create_publisher(PoseWithCovarianceStamped, "perception/object_pose", RELIABLE)
        self.status_pub = self.create_publisher(PoseEstimateStatus, "perception/status", RELIABLE)
        self.create_subscription(CameraInfo, "camera/camera_info", self.on_info, SENSOR)
        self.create_subscription(Image, "camera/image_raw", self.on_image, SENSOR)

    def on_info(self, message: CameraInfo) -> None:
        self.intrinsics = np.asarray(message.k, dtype=float).reshape(3, 3)

    def on_image(self, message: Image) -> None:
        status = PoseEstimateStatus(header=message.header)
        if message.encoding != "rgb8":
            status.message = f"unsupported encoding {message.encoding} (rgb8 expected)"
        elif self.intrinsics is None:
            status.message = "no camera_info yet"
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
                t = estimate.translation
                pose.pose.pose.position.x, pose.pose.pose.position.y, pose.pose.pose.position.z = (float(v) for v in t)
                q = pin.Quaternion(estimate.rotation).coeffs()
                o = pose.pose.pose.orientation
                o.x, o.y, o.z, o.w = (float(v) for v in q)
                pose.pose.covariance = [float(v) for v in estimate.covariance.ravel()]
                self.pose_pub.publish(pose)
        self.status_pub.publish(status)


def main(args: list[str] | None = None) -> None:
    run_node(PoseEstimation, args)
