"""The pose estimation node (iauv_perception.pose_estimation_node): an image that comes before the first
camera_info waits for it, so that which of the two the middleware delivers first changes nothing (two
lockstep runs with one seed once differed there); every image gets its status, stamped with it."""

from __future__ import annotations

import pytest
from iauv_common.ros.qos import RELIABLE, SENSOR
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, Image

from iauv_msgs.msg import PoseEstimateStatus
from iauv_perception.pose_estimation_node import PoseEstimation
from tests.support.ros_harness import Recorder, harness, wait_for

pytestmark = pytest.mark.process


def image(sec: int) -> Image:
    message = Image(encoding="mono8", width=2, height=2, step=2, data=bytes(4))  # refused, after the wait
    message.header.stamp.sec = sec
    return message


def test_an_image_before_the_first_camera_info_waits_for_it() -> None:
    with harness() as h:
        h.add(PoseEstimation(context=h.context, namespace="iauv"))
        camera = h.add(Node("camera", context=h.context, namespace="iauv"))
        images = camera.create_publisher(Image, "camera/image_raw", SENSOR)
        infos = camera.create_publisher(CameraInfo, "camera/camera_info", SENSOR)
        recorder = h.add(Recorder(h.context, {"perception/status": (PoseEstimateStatus, RELIABLE)}))
        assert wait_for(lambda: images.get_subscription_count() == 1 and infos.get_subscription_count() == 1)
        assert wait_for(lambda: recorder.count_publishers("/iauv/perception/status") == 1)
        images.publish(image(1))
        images.publish(image(2))
        assert wait_for(lambda: len(recorder.get("perception/status")) == 1)
        first = recorder.get("perception/status")[0]
        assert (first.header.stamp.sec, first.message) == (1, "no camera_info yet")  # the next image came first
        infos.publish(CameraInfo(k=[500.0, 0.0, 1.0, 0.0, 500.0, 1.0, 0.0, 0.0, 1.0]))
        assert wait_for(lambda: len(recorder.get("perception/status")) == 2)
        second = recorder.get("perception/status")[1]
        assert second.header.stamp.sec == 2 and "unsupported encoding mono8" in second.message
        images.publish(image(3))
        assert wait_for(lambda: len(recorder.get("perception/status")) == 3)
        assert recorder.get("perception/status")[2].header.stamp.sec == 3


def test_an_image_whose_camera_info_never_comes_is_answered_within_a_second_or_two() -> None:
    with harness() as h:
        h.add(PoseEstimation(context=h.context, namespace="iauv"))
        camera = h.add(Node("camera", context=h.context, namespace="iauv"))
        images = camera.create_publisher(Image, "camera/image_raw", SENSOR)
        recorder = h.add(Recorder(h.context, {"perception/status": (PoseEstimateStatus, RELIABLE)}))
        assert wait_for(lambda: images.get_subscription_count() == 1)
        assert wait_for(lambda: recorder.count_publishers("/iauv/perception/status") == 1)
        images.publish(image(5))
        assert wait_for(lambda: len(recorder.get("perception/status")) == 1, timeout=10.0)
        status = recorder.get("perception/status")[0]
        assert (status.header.stamp.sec, status.message) == (5, "no camera_info yet")
