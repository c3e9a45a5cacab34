"""The navigation node in the real simulator with the paper's sensor noise: 60 s of the navigation
phase (the vehicle accelerates to 0.25 m/s and cruises), against ground truth; the DVL is silenced for
5 s (30-35 s) by a relay between the simulator and the filter. Its /tf (REP-105) composes to its
estimates."""

from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import TwistWithCovarianceStamped
from iauv_common.geometry import homogeneous, quaternion_to_matrix
from iauv_common.ros.qos import RELIABLE
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from tf2_msgs.msg import TFMessage

from iauv_msgs.msg import MissionPhase
from tests.support.ros_harness import Recorder, harness, run_simulator, stamp_ns, wait_for
from tests.support.stack_harness import start_stack

pytestmark = pytest.mark.process

DROPOUT = (30.0, 35.0)  # [s] of sim time without DVL


class DvlRelay(Node):
    """dvl/twist -> dvl/relayed, except during DROPOUT."""

    def __init__(self, **options: object) -> None:
        super().__init__("dvl_relay", **options)
        self.publisher = self.create_publisher(TwistWithCovarianceStamped, "dvl/relayed", qos_profile_sensor_data)
        self.create_subscription(TwistWithCovarianceStamped, "dvl/twist", self.relay, qos_profile_sensor_data)

    def relay(self, message: TwistWithCovarianceStamped) -> None:
        if not DROPOUT[0] <= stamp_ns(message) * 1e-9 < DROPOUT[1]:
            self.publisher.publish(message)


def vector(v: object) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


@pytest.fixture(scope="module")
def errors() -> dict[str, np.ndarray]:
    with harness() as h:
        h.add(DvlRelay(context=h.context, namespace="iauv"))
        nodes = start_stack(h, MissionPhase.NAVIGATION, ideal=False, navigation_remaps={"dvl/twist": "dvl/relayed"})
        recorder = h.add(
            Recorder(
                h.context,
                {
                    "ground_truth/odom": (Odometry, RELIABLE),
                    "navigation/odom": (Odometry, RELIABLE),
                    "navigation/odom_local": (Odometry, RELIABLE),
                    "/tf": (TFMessage, RELIABLE),
                },
            )
        )
        assert wait_for(lambda: nodes["simulator"].count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(nodes["simulator"], 60.0, timeout=1200.0)
        wait_for(lambda: False, timeout=0.5)
        truth = {stamp_ns(m): m for m in recorder.get("ground_truth/odom")}
        estimates = recorder.get("navigation/odom")
        local = {stamp_ns(m): m for m in recorder.get("navigation/odom_local")}
        transforms = [m for m in recorder.get("/tf") if m.transforms[0].header.frame_id == "world"]
        transforms = [m for m in transforms if m.transforms[0].child_frame_id == "odom"]  # navigation's
    chain_errors = []
    by_stamp = {stamp_ns(m): m for m in estimates}
    for message in transforms:
        world_odom, odom_base = (matrix(t.transform.rotation, t.transform.translation) for t in message.transforms)
        stamp = stamp_ns(message.transforms[0])
        assert message.transforms[1].header.frame_id == "odom" and message.transforms[1].child_frame_id == "base_link"
        chain_errors.append(np.abs(world_odom @ odom_base - pose(by_stamp[stamp])).max())
        chain_errors.append(np.abs(odom_base - pose(local[stamp])).max())
    rows = []
    for estimate in estimates:
        stamp = stamp_ns(estimate)
        if stamp not in truth:
            continue
        t = truth[stamp]
        rows.append(
            [stamp * 1e-9]
            + list(vector(estimate.pose.pose.position) - vector(t.pose.pose.position))
            + list(vector(estimate.twist.twist.linear) - vector(t.twist.twist.linear))
        )
    table = np.array(rows)
    return {
        "time": table[:, 0],
        "position": table[:, 1:4],
        "velocity": table[:, 4:7],
        "tf_count": len(transforms),
        "estimate_count": len(estimates),
        "tf_chain_error": max(chain_errors),
    }


def matrix(rotation: object, translation: object) -> np.ndarray:
    q = np.array([rotation.x, rotation.y, rotation.z, rotation.w])
    return homogeneous(quaternion_to_matrix(q), vector(translation))


def pose(message: Odometry) -> np.ndarray:
    return matrix(message.pose.pose.orientation, message.pose.pose.position)


def test_navigation_tf_is_world_odom_then_odom_base_link_and_composes_to_the_estimates(errors: dict) -> None:
    """REP-105: odom -> base_link is navigation/odom_local, world -> odom -> base_link navigation/odom."""
    assert errors["tf_count"] == errors["estimate_count"] > 5000
    assert errors["tf_chain_error"] < 1e-9


def rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values**2)))


def test_sixty_seconds_with_the_papers_noise_stay_well_inside_the_sensor_sigmas(errors: dict) -> None:
    time = errors["time"]
    converged = (time >= 10.0) & ~((time >= DROPOUT[0]) & (time < DROPOUT[1] + 5.0))
    horizontal = rms(np.linalg.norm(errors["position"][converged, :2], axis=1))
    depth = rms(errors["position"][converged, 2])
    velocity = rms(np.linalg.norm(errors["velocity"][converged], axis=1))
    print(
        f"after 10 s (DVL dropout and 5 s after it left out): horizontal RMS {horizontal:.3f} m, depth RMS "
        f"{depth:.3f} m, velocity RMS {velocity * 100:.2f} cm/s over {time[-1]:.0f} s"
    )
    assert time[-1] >= 59.0
    assert horizontal < 0.5 * 1.2  # well below the GPS sigma
    assert depth < 0.3  # below the pressure sensor's sigma
    assert velocity < 0.01


def test_a_five_second_dvl_dropout_stays_bounded_and_recovers(errors: dict) -> None:
    time, velocity = errors["time"], np.linalg.norm(errors["velocity"], axis=1)
    during = (time >= DROPOUT[0]) & (time < DROPOUT[1])
    after = (time >= DROPOUT[1] + 5.0) & (time < DROPOUT[1] + 15.0)
    print(
        f"velocity error: max {velocity[during].max() * 100:.2f} cm/s during the dropout, RMS "
        f"{rms(velocity[after]) * 100:.2f} cm/s 5-15 s after it"
    )
    assert velocity[during].max() < 0.05
    assert rms(velocity[after]) < 0.01
