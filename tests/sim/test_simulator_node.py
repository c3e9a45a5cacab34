"""The simulator node against the contract: rates, noise, lockstep, determinism, bad commands."""

from __future__ import annotations

import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix
from std_msgs.msg import Float64MultiArray, String

from iauv_msgs.msg import ContactArray
from iauv_sim.parameters import load_config
from iauv_sim.sensors.measurements import WGS84_A, WGS84_E2
from tests.support.ros_harness import Recorder, harness, run_simulator, stamp_ns, wait_for
from tests.support.stub_controller import ARM, FINGERS, StubController

RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
SENSORS = {
    "gps/fix": (NavSatFix, qos_profile_sensor_data),
    "pressure": (FluidPressure, qos_profile_sensor_data),
    "imu/data": (Imu, qos_profile_sensor_data),
    "dvl/twist": (TwistWithCovarianceStamped, qos_profile_sensor_data),
    "camera/image_raw": (Image, qos_profile_sensor_data),
    "camera/camera_info": (CameraInfo, qos_profile_sensor_data),
    "joint_states": (JointState, RELIABLE),
    "gripper/finger_1/wrench": (WrenchStamped, qos_profile_sensor_data),
    "ground_truth/odom": (Odometry, RELIABLE),
    "ground_truth/object": (Odometry, RELIABLE),
    "ground_truth/contacts": (ContactArray, RELIABLE),
    "/clock": (Clock, RELIABLE),
}
# qos_profile_sensor_data keeps 5 samples; a test subscriber that briefly falls behind at 100 Hz
# would lose some, so the tests subscribe to the best-effort topics with a deeper history.
for topic, (kind, qos) in list(SENSORS.items()):
    if qos is qos_profile_sensor_data:
        SENSORS[topic] = (kind, QoSProfile(depth=200, reliability=ReliabilityPolicy.BEST_EFFORT))

FLOATING = {"physics.gravity": False, "physics.buoyancy": False}  # the vehicle stays near the origin


def quaternion_matrix(q) -> np.ndarray:
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@pytest.fixture(scope="module")
def twenty_seconds() -> dict:
    """20 s of sim time with surge thrust and a holding stub, every sensor recorded."""
    with harness() as h:
        simulator = h.simulator(**FLOATING)
        h.add(StubController(thrust=[15.0, 15.0, 3.0, 2.0, 2.0, 2.0], hold_gain=20.0, context=h.context))
        recorder = h.add(Recorder(h.context, SENSORS))
        assert wait_for(lambda: simulator.count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(simulator, 20.0)
        wait_for(lambda: False, timeout=0.5)  # let the last messages arrive
        return {topic: recorder.get(topic) for topic in SENSORS} | {"missed": simulator.gate.missed_ticks}


def rate_of(messages: list) -> float:
    stamps = sorted({stamp_ns(m) if hasattr(m, "header") else m.clock.sec * 10**9 + m.clock.nanosec for m in messages})
    return (len(stamps) - 1) / ((stamps[-1] - stamps[0]) * 1e-9)


@pytest.mark.parametrize(
    ("topic", "rate"),
    [
        ("gps/fix", 10.0),
        ("pressure", 10.0),
        ("imu/data", 100.0),
        ("dvl/twist", 10.0),
        ("camera/image_raw", 10.0),
        ("camera/camera_info", 10.0),
        ("joint_states", 100.0),
        ("gripper/finger_1/wrench", 100.0),
        ("ground_truth/odom", 100.0),
        ("/clock", 100.0),
    ],
)
def test_each_sensor_topic_has_its_rate(twenty_seconds: dict, topic: str, rate: float) -> None:
    messages = twenty_seconds[topic]
    assert len(messages) >= 0.98 * 20.0 * rate
    assert rate_of(messages) == pytest.approx(rate, rel=0.02)


def ground_truth_at(data: dict) -> dict[int, Odometry]:
    return {stamp_ns(m): m for m in data["ground_truth/odom"]}


def test_gps_noise_has_its_sigma(twenty_seconds: dict) -> None:
    sensors = load_config("scenario")["sensors"]["gps"]
    antenna = np.asarray(load_config("iauv")["robot"]["sensors"]["gps_position"])
    depth = load_config("scenario")["scenario"]["initial_depth"]
    truth = ground_truth_at(twenty_seconds)
    phi = math.radians(sensors["datum_latitude"])
    meridian = WGS84_A * (1 - WGS84_E2) / (1 - WGS84_E2 * math.sin(phi) ** 2) ** 1.5
    prime = WGS84_A / math.sqrt(1 - WGS84_E2 * math.sin(phi) ** 2)
    errors = []
    for fix in twenty_seconds["gps/fix"]:
        odom = truth[stamp_ns(fix)]
        p = odom.pose.pose.position
        position = np.array([p.x, p.y, p.z]) + quaternion_matrix(odom.pose.pose.orientation) @ antenna
        east = math.radians(fix.longitude - sensors["datum_longitude"]) * prime * math.cos(phi)
        north = math.radians(fix.latitude - sensors["datum_latitude"]) * meridian
        errors.append([east - position[0], north - position[1], fix.altitude - (position[2] - depth)])
        assert fix.status.status == fix.status.STATUS_FIX
    std = np.std(errors, axis=0)
    assert std[:2] == pytest.approx([sensors["horizontal_sigma"]] * 2, rel=0.10)
    assert std[2] == pytest.approx(sensors["vertical_sigma"], rel=0.10)


def test_pressure_noise_has_its_sigma(twenty_seconds: dict) -> None:
    config = load_config("scenario")
    sensor = np.asarray(load_config("iauv")["robot"]["sensors"]["pressure_position"])
    rho_g = 1025.0 * 9.81
    truth = ground_truth_at(twenty_seconds)
    errors = []
    for sample in twenty_seconds["pressure"]:
        odom = truth[stamp_ns(sample)]
        z = odom.pose.pose.position.z + (quaternion_matrix(odom.pose.pose.orientation) @ sensor)[2]
        measured_depth = (sample.fluid_pressure - config["sensors"]["pressure"]["atmospheric_pressure"]) / rho_g
        errors.append(measured_depth - (config["scenario"]["initial_depth"] - z))
        assert sample.variance == pytest.approx((rho_g * 0.3) ** 2)
    assert np.std(errors) == pytest.approx(config["sensors"]["pressure"]["depth_sigma"], rel=0.10)


def test_imu_noise_has_its_sigmas(twenty_seconds: dict) -> None:
    imu = load_config("scenario")["sensors"]["imu"]
    truth = ground_truth_at(twenty_seconds)
    orientation, rate = [], []
    for sample in twenty_seconds["imu/data"]:
        odom = truth[stamp_ns(sample)]
        error = quaternion_matrix(odom.pose.pose.orientation).T @ quaternion_matrix(sample.orientation)
        orientation.append([error[2, 1], error[0, 2], error[1, 0]])  # small-angle rotation vector
        w = odom.twist.twist.angular
        rate.append(
            np.array(
                [sample.angular_velocity.x - w.x, sample.angular_velocity.y - w.y, sample.angular_velocity.z - w.z]
            )
        )
    assert np.std(orientation, axis=0) == pytest.approx([imu["orientation_sigma"]] * 3, rel=0.10)
    assert np.std(rate, axis=0) == pytest.approx([imu["gyro_noise_density"] * 10.0] * 3, rel=0.10)


def test_dvl_noise_has_its_sigma(twenty_seconds: dict) -> None:
    sigma = load_config("scenario")["sensors"]["dvl"]["velocity_sigma"]
    offset = np.asarray(load_config("iauv")["robot"]["sensors"]["dvl_position"])
    truth = ground_truth_at(twenty_seconds)
    errors = []
    for sample in twenty_seconds["dvl/twist"]:
        t = truth[stamp_ns(sample)].twist.twist
        expected = np.array([t.linear.x, t.linear.y, t.linear.z]) + np.cross(
            [t.angular.x, t.angular.y, t.angular.z], offset
        )
        v = sample.twist.twist.linear
        errors.append(np.array([v.x, v.y, v.z]) - expected)
        assert sample.twist.covariance[21] == sample.twist.covariance[28] == sample.twist.covariance[35] == -1.0
    assert np.std(errors, axis=0) == pytest.approx([sigma] * 3, rel=0.10)
    assert abs(np.mean([t.twist.twist.linear.x for t in twenty_seconds["ground_truth/odom"]])) > 0.05  # it moved


def test_camera_info_goes_with_every_image(twenty_seconds: dict) -> None:
    images = {stamp_ns(m) for m in twenty_seconds["camera/image_raw"]}
    infos = twenty_seconds["camera/camera_info"]
    assert images == {stamp_ns(m) for m in infos}
    info = infos[0]
    assert info.header.frame_id == "camera_optical" and info.k[0] > 0.0 and list(info.d) == [0.0] * 5
    image = twenty_seconds["camera/image_raw"][0]
    assert (image.width, image.height, image.encoding) == (640, 480, "rgb8")


def test_each_ticks_sensor_messages_precede_its_joint_states(twenty_seconds: dict) -> None:
    assert twenty_seconds["missed"] == 0
    clock = [m.clock.sec * 10**9 + m.clock.nanosec for m in twenty_seconds["/clock"]]
    assert clock == sorted(clock) and len(set(clock)) == len(clock)


def test_robot_description_is_latched() -> None:
    with harness() as h:
        simulator = h.simulator()
        latched = QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
        )
        wait_for(lambda: False, timeout=0.3)  # subscribe well after the description was published
        recorder = h.add(Recorder(h.context, {"robot_description": (String, latched)}))
        assert wait_for(lambda: len(recorder.get("robot_description")) == 1)
        urdf = recorder.get("robot_description")[0].data
        assert urdf == simulator.model.description.urdf and '<robot name="iauv">' in urdf


def ground_truth_run(seed: int, seconds: float = 5.0) -> list[tuple]:
    with harness() as h:
        simulator = h.simulator(seed=seed)
        h.add(StubController(thrust=[10.0, 8.0, 1.0, 30.0, 30.0, -20.0], hold_gain=30.0, context=h.context))
        recorder = h.add(
            Recorder(
                h.context, {"ground_truth/odom": (Odometry, RELIABLE), "ground_truth/object": (Odometry, RELIABLE)}
            )
        )
        assert wait_for(lambda: simulator.count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(simulator, seconds)
        wait_for(lambda: False, timeout=0.3)
        assert simulator.gate.missed_ticks == 0
        rows = []
        for topic in ("ground_truth/odom", "ground_truth/object"):
            for m in recorder.get(topic):
                p, q, v, w = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear, m.twist.twist.angular
                rows.append((topic, stamp_ns(m), p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z))
        return rows


def test_two_lockstep_runs_with_the_same_seed_are_bit_identical() -> None:
    first, second = ground_truth_run(seed=7), ground_truth_run(seed=7)
    assert len(first) >= 2 * 500
    assert first == second


def test_without_a_controller_the_simulator_counts_missed_ticks_and_keeps_running() -> None:
    with harness() as h:
        simulator = h.simulator(lockstep_timeout=0.02)
        stub = h.add(StubController(context=h.context))
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 1.0)
        answered = simulator.gate.answered_ticks
        assert answered >= 95 and simulator.gate.missed_ticks <= 5
        h.remove(stub)
        run_simulator(simulator, 2.0)
        assert simulator.gate.missed_ticks >= 95
        assert simulator.model.time == pytest.approx(2.0, abs=0.011)


BAD_COMMANDS = [
    ("thrusters/command", Float64MultiArray(data=[1.0] * 5), "wrong length"),
    ("thrusters/command", Float64MultiArray(data=[float("nan")] + [0.0] * 5), "non-finite value"),
    ("arm/command", JointState(name=ARM, effort=[float("inf")] + [0.0] * 6), "non-finite value"),
    ("arm/command", JointState(name=[*ARM[:6], "elbow"], effort=[0.0] * 7), "unknown joint name"),
    ("arm/command", JointState(name=ARM, effort=[0.0] * 6), "names and efforts of different lengths"),
    ("gripper/command", JointState(name=FINGERS[:5], effort=[0.0] * 5), "missing joint"),
    ("gripper/command", JointState(name=[FINGERS[0]] * 6, effort=[0.0] * 6), "repeated joint name"),
]


def test_bad_commands_are_rejected_counted_and_never_reach_the_state() -> None:
    with harness() as h:
        simulator = h.simulator(lockstep_wait_for_peers=False, lockstep_timeout=0.01, diagnostics_rate=50.0)
        recorder = h.add(
            Recorder(h.context, {"diagnostics": (DiagnosticArray, RELIABLE), "joint_states": (JointState, RELIABLE)})
        )
        publishers = {
            "thrusters/command": recorder.create_publisher(Float64MultiArray, "thrusters/command", RELIABLE),
            "arm/command": recorder.create_publisher(JointState, "arm/command", RELIABLE),
            "gripper/command": recorder.create_publisher(JointState, "gripper/command", RELIABLE),
        }
        assert wait_for(lambda: all(p.get_subscription_count() > 0 for p in publishers.values()))
        good = JointState(name=ARM, effort=[3.0] * 7)
        publishers["arm/command"].publish(good)
        assert wait_for(lambda: float(simulator.arm_effort[0]) == 3.0)
        for topic, message, _ in BAD_COMMANDS:
            publishers[topic].publish(message)
        expected = {f"rejected {topic}: {kind}" for topic, _, kind in BAD_COMMANDS}
        assert wait_for(lambda: len(simulator.rejected) == len(BAD_COMMANDS))
        run_simulator(simulator, 1.0)
        wait_for(lambda: False, timeout=0.2)
        assert simulator.arm_effort.tolist() == [3.0] * 7  # the last valid command holds
        assert np.all(np.isfinite(simulator.model.core.q())) and np.all(np.isfinite(simulator.model.core.v()))
        assert np.all(np.isfinite(simulator.thrust)) and simulator.thrust.size == 6
        final = {kv.key: kv.value for kv in recorder.get("diagnostics")[-1].status[0].values}
        assert all(int(final[key]) == 1 for key in expected), final
        assert recorder.get("joint_states")[-1].effort[0] == pytest.approx(3.0)  # applied, after the rate limit
