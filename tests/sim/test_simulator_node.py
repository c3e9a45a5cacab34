"""iauv_sim.simulator_node against the contract: rates, noise, frames, the start-up, lockstep, determinism,
silent controllers and their safe state, stamped commands, the actuation delay, bad commands, sensor stamps off
the tick."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from iauv_common import contract
from iauv_common.geodesy import geodetic_to_local
from iauv_common.geometry import homogeneous, quaternion_to_matrix
from iauv_common.robot_model import RobotModel
from iauv_common.ros.qos import LATCHED, LATCHED_PER_PUBLISHER
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix
from std_msgs.msg import Float64MultiArray, String
from tf2_msgs.msg import TFMessage

from iauv_msgs.msg import ContactArray, Readiness, SimulatorInfo, ThrusterCommand
from tests.support.configuration import robot, simulator
from tests.support.ros_harness import Recorder, harness, run_simulator, stamp_ns, wait_for
from tests.support.stub_controller import ARM, FINGERS, StubController

pytestmark = pytest.mark.process

SIM = simulator()
ROBOT = robot()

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
    "/tf": (TFMessage, RELIABLE),
    "/tf_static": (TFMessage, LATCHED),
    "robot_description": (String, LATCHED),
}
# qos_profile_sensor_data keeps 5 samples; a test subscriber that briefly falls behind at 100 Hz
# would lose some, so the tests subscribe to the best-effort topics with a deeper history.
for topic, (kind, qos) in list(SENSORS.items()):
    if qos is qos_profile_sensor_data:
        SENSORS[topic] = (kind, QoSProfile(depth=200, reliability=ReliabilityPolicy.BEST_EFFORT))

FLOATING = {"physics.gravity": False, "physics.buoyancy": False}  # the vehicle stays near the origin


def quaternion_matrix(q) -> np.ndarray:
    return quaternion_to_matrix(np.array([q.x, q.y, q.z, q.w]))


@pytest.fixture(scope="module")
def twenty_seconds() -> dict:
    """20 s of sim time with surge thrust and a holding stub, every sensor recorded."""
    with harness() as h:
        simulator = h.simulator(**FLOATING)
        h.add(
            StubController(thrust=[15.0, 15.0, 3.0, 2.0, 2.0, 2.0], hold_gain=20.0, context=h.context, namespace="iauv")
        )
        recorder = h.add(Recorder(h.context, SENSORS))
        assert wait_for(lambda: simulator.count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(simulator, 20.0)
        wait_for(lambda: False, timeout=0.5)  # let the last messages arrive
        return {topic: recorder.get(topic) for topic in SENSORS} | {"unanswered": simulator.gate.unanswered_ticks}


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
    gps = SIM.sensors.gps
    antenna = np.asarray(ROBOT.sensors.gps_position)
    depth = SIM.scenario.initial_depth
    truth = ground_truth_at(twenty_seconds)
    errors = []
    for fix in twenty_seconds["gps/fix"]:
        odom = truth[stamp_ns(fix)]
        p = odom.pose.pose.position
        position = np.array([p.x, p.y, p.z]) + quaternion_matrix(odom.pose.pose.orientation) @ antenna
        east, north = geodetic_to_local(fix.latitude, fix.longitude, gps.datum_latitude, gps.datum_longitude)
        errors.append([east - position[0], north - position[1], fix.altitude - (position[2] - depth)])
        assert fix.status.status == fix.status.STATUS_FIX and fix.header.frame_id == "gps_link"
    std = np.std(errors, axis=0)
    assert std[:2] == pytest.approx([gps.horizontal_sigma] * 2, rel=0.10)
    assert std[2] == pytest.approx(gps.vertical_sigma, rel=0.10)


def test_pressure_noise_has_its_sigma(twenty_seconds: dict) -> None:
    sensor = np.asarray(ROBOT.sensors.pressure_position)
    rho_g = ROBOT.water_density * ROBOT.gravity
    truth = ground_truth_at(twenty_seconds)
    errors = []
    for sample in twenty_seconds["pressure"]:
        odom = truth[stamp_ns(sample)]
        z = odom.pose.pose.position.z + (quaternion_matrix(odom.pose.pose.orientation) @ sensor)[2]
        measured_depth = (sample.fluid_pressure - SIM.sensors.pressure.atmospheric_pressure) / rho_g
        errors.append(measured_depth - (SIM.scenario.initial_depth - z))
        assert sample.variance == pytest.approx((rho_g * SIM.sensors.pressure.depth_sigma) ** 2)
    assert np.std(errors) == pytest.approx(SIM.sensors.pressure.depth_sigma, rel=0.10)


def test_imu_noise_has_its_sigmas(twenty_seconds: dict) -> None:
    imu = SIM.sensors.imu.model_dump()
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
    sigma = SIM.sensors.dvl.velocity_sigma
    offset = np.asarray(ROBOT.sensors.dvl_position)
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


def test_every_tick_has_its_joint_states_and_sim_time_only_grows(twenty_seconds: dict) -> None:
    assert twenty_seconds["unanswered"] == 0
    clock = [m.clock.sec * 10**9 + m.clock.nanosec for m in twenty_seconds["/clock"]]
    assert clock == sorted(clock) and len(set(clock)) == len(clock)
    ticks = sorted(stamp_ns(m) for m in twenty_seconds["joint_states"])
    assert ticks == [k * 10_000_000 for k in range(len(ticks))]  # tick k at k control periods, from 0


def transform_matrix(t) -> np.ndarray:
    r, p = t.transform.rotation, t.transform.translation
    return homogeneous(quaternion_matrix(r), [p.x, p.y, p.z])


def pose_matrix(m: Odometry) -> np.ndarray:
    p = m.pose.pose.position
    return homogeneous(quaternion_matrix(m.pose.pose.orientation), [p.x, p.y, p.z])


def test_tf_has_every_link_at_every_tick_and_composes_to_the_true_poses(twenty_seconds: dict) -> None:
    """The true vehicle, every URDF link and the object on /tf and /tf_static; the chain from world
    through ground_truth/base_link and the joint transforms lands where Pinocchio puts each link from
    joint_states, and world -> ground_truth/base_link and world -> object are the ground truth."""
    (static,) = twenty_seconds["/tf_static"]
    (description,) = twenty_seconds["robot_description"]
    robot = RobotModel(description.data)
    links = [f.name for f in robot.model.frames if f.type == pin.FrameType.BODY and f.name != "universe"]
    fixed = {t.child_frame_id: t for t in static.transforms}
    assert fixed["world_ned"].header.frame_id == "world"
    by_stamp = {stamp_ns(m.transforms[0]): m for m in twenty_seconds["/tf"]}
    odom = {stamp_ns(m): m for m in twenty_seconds["ground_truth/odom"]}
    obj = {stamp_ns(m): m for m in twenty_seconds["ground_truth/object"]}
    joints = {stamp_ns(m): m for m in twenty_seconds["joint_states"]}
    assert set(by_stamp) == set(odom) and len(by_stamp) > 1900
    for stamp in sorted(by_stamp)[::200]:
        tree = {t.child_frame_id: t for t in by_stamp[stamp].transforms} | fixed
        assert all(stamp_ns(t) == stamp for t in by_stamp[stamp].transforms)
        assert set(links) - {"base_link"} <= set(tree), sorted(set(links) - set(tree))
        np.testing.assert_allclose(
            transform_matrix(tree["ground_truth/base_link"]), pose_matrix(odom[stamp]), atol=1e-9
        )
        np.testing.assert_allclose(transform_matrix(tree["object"]), pose_matrix(obj[stamp]), atol=1e-9)
        state = joints[stamp]
        q = robot.configuration(dict(zip(state.name, state.position, strict=True)))
        world_base = transform_matrix(tree["ground_truth/base_link"])
        for link in links:
            chain, frame = np.eye(4), link
            while frame != "base_link":
                chain = transform_matrix(tree[frame]) @ chain
                frame = tree[frame].header.frame_id
            expected = world_base @ robot.placement_in_base(q, link).homogeneous
            np.testing.assert_allclose(world_base @ chain, expected, atol=1e-6, err_msg=link)


def test_robot_description_is_latched() -> None:
    with harness() as h:
        simulator = h.simulator()
        wait_for(lambda: False, timeout=0.3)  # subscribe well after the description was published
        recorder = h.add(Recorder(h.context, {"robot_description": (String, LATCHED)}))
        assert wait_for(lambda: len(recorder.get("robot_description")) == 1)
        urdf = recorder.get("robot_description")[0].data
        assert urdf == simulator.model.description.urdf and '<robot name="iauv">' in urdf


def ground_truth_run(seed: int, seconds: float = 5.0) -> list[tuple]:
    with harness() as h:
        simulator = h.simulator(seed=seed)
        h.add(
            StubController(
                thrust=[10.0, 8.0, 1.0, 30.0, 30.0, -20.0], hold_gain=30.0, context=h.context, namespace="iauv"
            )
        )
        recorder = h.add(
            Recorder(
                h.context, {"ground_truth/odom": (Odometry, RELIABLE), "ground_truth/object": (Odometry, RELIABLE)}
            )
        )
        assert wait_for(lambda: simulator.count_subscribers("/iauv/ground_truth/odom") > 0)
        run_simulator(simulator, seconds)
        wait_for(lambda: False, timeout=0.3)
        assert simulator.gate.unanswered_ticks == 0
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


def test_a_silent_controller_is_no_longer_waited_for_and_its_actuators_go_to_their_safe_state() -> None:
    with harness() as h:
        simulator = h.simulator(lockstep_timeout=0.05, command_timeout=0.2)
        stub = h.add(StubController(thrust=[5.0] * 6, arm_effort=1.0, context=h.context, namespace="iauv"))
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 1.0)
        # the stub answered: no actuator went without a command for command_timeout (a loaded machine may
        # leave a few ticks unanswered within the 50 ms lockstep_timeout: 2 of 100 beside two missions)
        assert simulator.gate.unanswered_ticks < 50 and simulator.hold == {}
        h.remove(stub)
        start = time.monotonic()
        run_simulator(simulator, 3.0)
        # one tick waits for the silent controller, the next ones wait while nothing answers at all
        assert simulator.gate.unanswered_ticks >= 195
        assert set(simulator.hold) == {"thrusters", "arm", "gripper"}
        assert simulator.model.applied_thrust() == pytest.approx(np.zeros(6), abs=1e-9)  # ramped down to zero
        held = simulator.hold["arm"]
        assert np.max(np.abs(simulator.model.joint_positions()[:7] - held)) < 0.15  # the arm holds where it was
        assert time.monotonic() - start > 1.0


def stop_stub(stub: subprocess.Popen, log: Path) -> None:
    """SIGINT, and SIGKILL if the stub has not exited 30 s later: twice in fresh-clone suites it had not
    (blocked in rclpy.spin's wait, its stack showed; it now waits 0.1 s at a time), and once the test of
    the simulator failed for it. Its threads' stacks (tests.support.stub_controller, SIGUSR1) then go
    into a warning."""
    stub.send_signal(signal.SIGINT)
    try:
        stub.wait(30)
    except subprocess.TimeoutExpired:
        stub.send_signal(signal.SIGUSR1)
        time.sleep(2.0)
        stub.kill()
        stub.wait(30)
        warnings.warn(f"the stub controller did not stop within 30 s of SIGINT:\n{log.read_text()}", stacklevel=2)


@pytest.mark.parametrize("liveliness", [True, False], ids=["alive-by-liveliness", "no-lease"])
def test_a_stalled_controller_alive_by_liveliness_is_awaited_and_its_tick_answered(
    liveliness: bool, tmp_path: Path
) -> None:
    """A controller in a process of its own stalls 0.5 s on one tick (10x lockstep_timeout), as a loaded
    machine stalled the stack: when its writers offer a liveliness lease (the stack's do) the simulator
    knows it is alive and awaits it, and the tick is answered; a writer it cannot tell alive is given
    lockstep_timeout. (Liveliness is a matter between processes: a writer of the simulator's own process
    is never reported.)"""
    command = [sys.executable, "-m", "tests.support.stub_controller", "--stamped", "--stall-at", "20"]
    command += ["--stall-for", "0.5", *(["--liveliness"] if liveliness else []), "--ros-args", "-r", "__ns:=/iauv"]
    with harness() as h:
        simulator = h.simulator(lockstep_timeout=0.05, lockstep_live_timeout=30.0)
        log = tmp_path / "stub.log"
        with open(log, "w") as output:
            stub = subprocess.Popen(command, stdout=output, stderr=subprocess.STDOUT)
        try:
            assert wait_for(lambda: simulator.count_publishers("/iauv/gripper/command") > 0, 60.0)
            if liveliness:
                assert wait_for(lambda: len(simulator.gate.timing()["live"]) == 3, 30.0), simulator.gate.timing()
            run_simulator(simulator, 0.5)
        finally:
            stop_stub(stub, log)
        unanswered = simulator.gate.timing()["unanswered_ticks"]
        assert (unanswered == 0) if liveliness else (unanswered >= 1), unanswered


def test_the_simulator_waits_for_the_stacks_handshake_and_publishes_its_info() -> None:
    with harness() as h:
        simulator = h.simulator(startup="handshake")
        recorder = h.add(Recorder(h.context, {"simulator/info": (SimulatorInfo, LATCHED)}))
        h.add(StubController(thrust=[0.0] * 6, context=h.context, namespace="iauv", stamped=True))
        ready = recorder.create_publisher(Readiness, "stack/ready", LATCHED)
        thread = threading.Thread(target=simulator.run, kwargs={"until": 0.5}, daemon=True)
        thread.start()
        wait_for(lambda: False, timeout=1.0)
        assert simulator.tick == 0  # no tick before stack/ready says ready
        ready.publish(Readiness(node="stack", ready=False, detail="navigation"))
        wait_for(lambda: False, timeout=0.5)
        assert simulator.tick == 0
        ready.publish(Readiness(node="stack", ready=True))
        thread.join(30.0)
        assert simulator.tick == 50
        (info,) = recorder.get("simulator/info")
        assert info.contract_version == 2 and info.stepping == "lockstep" and info.control_period_ns == 10_000_000
        assert {"/iauv/joint_states", "/iauv/imu/data", "/iauv/ground_truth/odom"} <= set(info.published_topics)


def test_the_first_tick_waits_until_the_graph_shows_each_recorder_on_the_topics_it_records() -> None:
    """A recorder that says it records joint_states (its node_ready) but that the graph does not show
    subscribed yet holds tick 0 back, so that the bag does not lose the first ticks (the graph can lag
    the recorder's own view of its subscriptions); once it subscribes, it gets tick 0."""
    with harness() as h:
        simulator = h.simulator(startup="handshake")
        h.add(StubController(thrust=[0.0] * 6, context=h.context, namespace="iauv", stamped=True))
        announcer = h.add(Recorder(h.context, {}, namespace="announcer"))
        node_ready = announcer.create_publisher(Readiness, "/iauv/stack/node_ready", LATCHED_PER_PUBLISHER)
        ready = announcer.create_publisher(Readiness, "/iauv/stack/ready", LATCHED)
        node_ready.publish(Readiness(node="/iauv/test_recorder", ready=True, recorded_topics=["/iauv/joint_states"]))
        assert wait_for(lambda: "/iauv/test_recorder" in simulator.recorded)
        ready.publish(Readiness(node="stack", ready=True))
        thread = threading.Thread(target=simulator.run, kwargs={"until": 0.3}, daemon=True)
        thread.start()
        wait_for(lambda: False, timeout=1.0)
        assert simulator.tick == 0  # the recorder it was told of is not subscribed
        recorder = h.add(Recorder(h.context, {"joint_states": (JointState, RELIABLE)}))
        thread.join(60.0)
        assert simulator.tick == 30
        assert wait_for(lambda: len(recorder.get("joint_states")) == 30)
        assert stamp_ns(recorder.get("joint_states")[0]) == 0


def drive_with_stray_publishers(stray: bool) -> tuple[np.ndarray, dict, dict]:
    """2 s of a v2 stub's stamped thrust, with or without a stray node pushing 1e9 N at 100 Hz, unstamped
    and stamped half a tick off the ticks; the vehicle's final state and the figures."""
    with harness() as h:
        simulator = h.simulator(diagnostics_rate=50.0)
        h.add(StubController(thrust=[4.0] * 6, hold_gain=10.0, context=h.context, namespace="iauv", stamped=True))
        recorder = h.add(Recorder(h.context, {"diagnostics": (DiagnosticArray, RELIABLE)}))
        if stray:
            push = recorder.create_publisher(Float64MultiArray, "thrusters/command", RELIABLE)
            rogue = recorder.create_publisher(ThrusterCommand, "thrusters/command_stamped", RELIABLE)
            off_tick = ThrusterCommand(thrust=[1e9] * 6)
            off_tick.header.stamp.nanosec = 5_000_000
            recorder.create_timer(0.01, lambda: push.publish(Float64MultiArray(data=[1e9] * 6)))
            recorder.create_timer(0.01, lambda: rogue.publish(off_tick))
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 2.0)
        values = {kv.key: kv.value for kv in recorder.get("diagnostics")[-1].status[0].values}
        state = simulator.model.vehicle_state()
        return np.concatenate([state.position, state.orientation]), simulator.gate.timing()["refused"], values


def test_a_stray_publisher_of_thrust_cannot_take_the_vehicle_over() -> None:
    """A v2 stack's stamped thrust drives the vehicle; unstamped commands are then refused and counted,
    wrong stamps too, and the second publisher on a command topic is reported: the vehicle moves exactly
    as without the stray publisher (lockstep, same seed)."""
    alone, _, _ = drive_with_stray_publishers(stray=False)
    disturbed, refused, values = drive_with_stray_publishers(stray=True)
    assert disturbed.tolist() == alone.tolist()
    assert refused.get("thrusters unstamped while stamped thrust commands drive the thrusters", 0) > 50
    assert refused.get("thrusters foreign stamp", 0) > 50
    assert int(values["publishers thrusters/command_stamped"]) == 2


def test_sensor_stamps_can_be_offset_from_the_tick() -> None:
    with harness() as h:
        simulator = h.simulator(**{"sensors.stamp_offset": 0.003})
        h.add(StubController(context=h.context, namespace="iauv"))
        recorder = h.add(
            Recorder(h.context, {"imu/data": SENSORS["imu/data"], "joint_states": SENSORS["joint_states"]})
        )
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 0.5)
        wait_for(lambda: False, timeout=0.3)
        ticks = {stamp_ns(m) for m in recorder.get("joint_states")}
        imu = sorted(stamp_ns(m) for m in recorder.get("imu/data"))
        assert imu[0] == 0 and all(s + 3_000_000 in ticks for s in imu[1:])


def test_commands_act_actuation_delay_ticks_after_the_tick_they_answer() -> None:
    """actuation_delay 3: the stub's answer to tick k (arm effort 0.01 k) drives the arm at tick k + 3,
    and its first answer at ticks 0 to 3."""
    with harness() as h:
        simulator = h.simulator(actuation_delay=3)
        stub = h.add(StubController(stamped=True, context=h.context, namespace="iauv"))
        stub.before_answer = lambda: setattr(stub, "arm_effort", 0.01 * stub.ticks)
        applied: list[tuple[int, float]] = []
        apply = simulator.apply

        def record(now: int, commands: dict[str, np.ndarray | None]) -> None:
            applied.append((now, float(commands["arm"][0])))
            apply(now, commands)

        simulator.apply = record
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 0.2)
    assert [now for now, _ in applied] == [k * SIM.period_ns for k in range(20)]
    assert [effort for _, effort in applied] == pytest.approx([0.01 * max(k - 3, 0) for k in range(20)])


BAD_COMMANDS = [
    ("thrusters/command", Float64MultiArray(data=[1.0] * 5), "wrong length"),
    ("thrusters/command", Float64MultiArray(data=[float("nan")] + [0.0] * 5), "non-finite value"),
    ("arm/command", JointState(name=ARM, effort=[float("inf")] + [0.0] * 6), "non-finite value"),
    ("arm/command", JointState(name=[*ARM[:6], "elbow"], effort=[0.0] * 7), "unknown joint name"),
    ("arm/command", JointState(name=ARM, effort=[0.0] * 6), "names and efforts of different lengths"),
    ("gripper/command", JointState(name=FINGERS[:5], effort=[0.0] * 5), "missing joint"),
    ("gripper/command", JointState(name=[FINGERS[0]] * 6, effort=[0.0] * 6), "repeated joint name"),
]


def test_the_last_diagnostics_count_every_tick_stepped() -> None:
    """At its end the simulator publishes diagnostics at once, whatever their rate (here one an hour:
    none before)."""
    with harness() as h:
        simulator = h.simulator(diagnostics_rate=1.0 / 3600.0)
        h.add(StubController(context=h.context, namespace="iauv"))
        recorder = h.add(Recorder(h.context, {"diagnostics": (DiagnosticArray, RELIABLE)}))
        assert wait_for(lambda: simulator.count_publishers("/iauv/arm/command") > 0)
        run_simulator(simulator, 0.5)
        assert not recorder.get("diagnostics")
        simulator.publish_final_diagnostics()
        assert wait_for(lambda: len(recorder.get("diagnostics")) == 1)
        values = {kv.key: kv.value for kv in recorder.get("diagnostics")[-1].status[0].values}
        assert int(values["ticks"]) == simulator.gate.timing()["ticks"] >= 50
        assert float(values["sim_time"]) == pytest.approx(simulator.tick * 0.01)
        assert values[contract.FINAL_DIAGNOSTICS_KEY] == "true"


def test_bad_commands_are_rejected_counted_and_never_reach_the_state() -> None:
    with harness() as h:
        simulator = h.simulator(diagnostics_rate=50.0)
        stub = h.add(StubController(arm_effort=3.0, context=h.context, namespace="iauv"))
        recorder = h.add(
            Recorder(h.context, {"diagnostics": (DiagnosticArray, RELIABLE), "joint_states": (JointState, RELIABLE)})
        )
        publishers = {
            "thrusters/command": recorder.create_publisher(Float64MultiArray, "thrusters/command", RELIABLE),
            "arm/command": recorder.create_publisher(JointState, "arm/command", RELIABLE),
            "gripper/command": recorder.create_publisher(JointState, "gripper/command", RELIABLE),
        }
        assert wait_for(lambda: all(p.get_subscription_count() > 0 for p in publishers.values()))
        stub.before_answer = lambda: [publishers[topic].publish(message) for topic, message, _ in BAD_COMMANDS]
        run_simulator(simulator, 1.0)
        wait_for(lambda: False, timeout=0.2)
        expected = {f"rejected {topic}: {kind}" for topic, _, kind in BAD_COMMANDS}
        assert np.all(np.isfinite(simulator.model.core.q())) and np.all(np.isfinite(simulator.model.core.v()))
        final = {kv.key: kv.value for kv in recorder.get("diagnostics")[-1].status[0].values}
        ticks = int(final["ticks"])
        assert all(int(final[key]) >= ticks - 2 for key in expected), final  # one of each, every tick
        assert int(final["unanswered_ticks"]) == 0  # the stub's valid commands answered every tick
        assert contract.FINAL_DIAGNOSTICS_KEY not in final  # periodic ones: the simulator goes on
        assert recorder.get("joint_states")[-1].effort[0] == pytest.approx(3.0)  # applied, after the rate limit
