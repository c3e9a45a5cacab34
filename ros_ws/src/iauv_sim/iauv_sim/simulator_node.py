"""The simulator node: the simulator side of the simulator <-> stack contract (docs/interfaces.md).

Thin: parameters, topics, conversions and timing; the physics is iauv_sim.physics, the sensors
iauv_sim.sensors, the protocol iauv_sim.lockstep and the command checks iauv_sim.commands.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections import Counter

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy._rclpy_pybind11 import RCLError
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix, NavSatStatus
from std_msgs.msg import Float64MultiArray, String
from visualization_msgs.msg import MarkerArray

from iauv_msgs.msg import ContactArray
from iauv_sim import ros_messages as msgs
from iauv_sim.commands import Fault, validate_efforts, validate_thrust
from iauv_sim.description.urdf_builder import ARM_JOINTS, FINGER_JOINTS, FINGERS
from iauv_sim.lockstep import LockstepGate
from iauv_sim.node_parameters import declare_tree
from iauv_sim.parameters import load_config
from iauv_sim.physics.model import IAUVModel, object_description
from iauv_sim.scenario import parse_scenario, place_initial_state
from iauv_sim.scene_markers import SceneMarkers
from iauv_sim.sensors.camera import CameraRenderer, MarkerLayout, Scene, parse_camera_config
from iauv_sim.sensors.measurements import Imu as ImuModel
from iauv_sim.sensors.measurements import (
    ImuKinematics,
    absolute_pressure,
    dvl_velocity,
    gps_fix,
    parse_sensor_configs,
    strapdown_means,
)
from iauv_sim.sensors.schedule import RateSchedule

COMMAND_TOPICS = ("thrusters/command", "arm/command", "gripper/command")
# joint_states is the lockstep tick marker: reliable so that a lost sample cannot stall a tick (a
# reliable publisher also serves best-effort subscribers). Ground truth is reliable so that bags hold
# every sample. Commands are reliable, depth 10 (the controllers' default).
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Simulator(Node):
    """The I-AUV, the object and the sea floor, with the paper's sensors, stepped in lockstep or real time."""

    def __init__(self, **node_options: object) -> None:
        super().__init__("simulator", namespace="iauv", **node_options)
        settings = declare_tree(self, load_config("scenario"))
        robot = declare_tree(self, load_config("iauv"))["robot"]
        obj_tree = declare_tree(self, load_config("object"))["object"]
        self.settings = settings
        self.stepping = str(settings["stepping"])
        if self.stepping not in ("lockstep", "realtime"):
            raise ValueError(f"stepping must be lockstep or realtime, got {self.stepping!r}")
        self.period = float(settings["control_period"])
        if not 0.0 < self.period <= 0.1:
            raise ValueError("control_period must be in (0, 0.1] s")
        self.object = object_description(obj_tree)
        self.scenario = parse_scenario(settings["scenario"], settings["physics"], self.object)
        self.model = IAUVModel(robot, self.object, self.scenario.physics)
        self.model.steps_for(self.period)  # the control period must be a whole number of steps
        place_initial_state(self.model, self.scenario)
        self.rng = np.random.default_rng(int(settings["seed"]))
        sensors = settings["sensors"]
        self.gps_config, self.pressure_config, imu_config, self.dvl_config = parse_sensor_configs(sensors)
        self.imu = ImuModel(imu_config)
        self.imu_previous: ImuKinematics | None = None
        self.imu_covariances = tuple(
            [float(v) for v in np.diag([sigma**2] * 3).ravel()]
            for sigma in (imu_config.orientation_sigma, imu_config.gyro_sigma, imu_config.accel_sigma)
        )
        self.gt_odom, self.gt_object, self.gt_contacts = Odometry(), Odometry(), ContactArray()
        self.camera_config = parse_camera_config(sensors["camera"])
        self.renderer = CameraRenderer(
            self.camera_config,
            MarkerLayout(
                self.object.marker_positions,
                self.object.marker_normals,
                self.object.marker_hues,
                self.object.marker_radius,
            ),
        )
        self.schedules = {
            name: RateSchedule(float(sensors[name]["rate"]), self.period)
            for name in ("gps", "pressure", "imu", "dvl", "joint_states", "wrench", "camera")
        }
        self.schedules["ground_truth"] = RateSchedule(float(settings["ground_truth_rate"]), self.period)
        self.schedules["markers"] = RateSchedule(float(settings["markers_rate"]), self.period)
        self.scene_markers = SceneMarkers(self.model, self.scenario.floor_z)
        self.gravity = float(robot["gravity"]) if self.scenario.physics.gravity else 0.0
        self.hydrostatic_gravity = float(robot["gravity"])
        self.rho = float(robot["water_density"])
        self.dvl_offset = np.asarray(robot["sensors"]["dvl_position"], dtype=float)

        lockstep_topics = [str(t) for t in settings["lockstep_commands"]]
        unknown = [t for t in lockstep_topics if t not in COMMAND_TOPICS]
        if unknown:
            raise ValueError(f"lockstep_commands: unknown topics {unknown}; the command topics are {COMMAND_TOPICS}")
        self.gate = LockstepGate(lockstep_topics, float(settings["lockstep_timeout"]))

        self.commands_lock = threading.Lock()
        self.thrust = np.zeros(self.model.core.num_thrusters)
        self.arm_effort = np.zeros(len(ARM_JOINTS))
        self.gripper_effort = np.zeros(len(FINGER_JOINTS))
        self.rejected: Counter[tuple[str, Fault]] = Counter()

        self.clock_pub = self.create_publisher(Clock, "/clock", RELIABLE)
        self.gps_pub = self.create_publisher(NavSatFix, "gps/fix", qos_profile_sensor_data)
        self.pressure_pub = self.create_publisher(FluidPressure, "pressure", qos_profile_sensor_data)
        self.imu_pub = self.create_publisher(Imu, "imu/data", qos_profile_sensor_data)
        self.dvl_pub = self.create_publisher(TwistWithCovarianceStamped, "dvl/twist", qos_profile_sensor_data)
        self.image_pub = self.create_publisher(Image, "camera/image_raw", qos_profile_sensor_data)
        self.info_pub = self.create_publisher(CameraInfo, "camera/camera_info", qos_profile_sensor_data)
        self.joint_pub = self.create_publisher(JointState, "joint_states", RELIABLE)
        self.wrench_pubs = [
            self.create_publisher(WrenchStamped, f"gripper/{finger}/wrench", qos_profile_sensor_data)
            for finger in FINGERS
        ]
        self.description_pub = self.create_publisher(String, "robot_description", LATCHED)
        self.gt_odom_pub = self.create_publisher(Odometry, "ground_truth/odom", RELIABLE)
        self.gt_object_pub = self.create_publisher(Odometry, "ground_truth/object", RELIABLE)
        self.gt_contacts_pub = self.create_publisher(ContactArray, "ground_truth/contacts", RELIABLE)
        self.markers_pub = self.create_publisher(MarkerArray, "scene/markers", RELIABLE)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, "diagnostics", RELIABLE)
        self.create_subscription(Float64MultiArray, "thrusters/command", self.on_thrust, RELIABLE)
        self.create_subscription(JointState, "arm/command", self.on_arm, RELIABLE)
        self.create_subscription(JointState, "gripper/command", self.on_gripper, RELIABLE)
        self.description_pub.publish(String(data=self.model.description.urdf))
        self.ticks = 0
        self.stop_requested = threading.Event()
        self.diagnostics_period = 1.0 / float(settings["diagnostics_rate"])
        self.last_diagnostics = (time.monotonic(), 0.0)
        self.get_logger().info(
            f"simulator ready: {self.stepping} stepping, {self.period * 1e3:.0f} ms ticks, "
            f"{self.scenario.physics.scheme} at {self.scenario.physics.step:g} s, seed {int(settings['seed'])}"
        )

    # -- commands --------------------------------------------------------------------------------
    def reject(self, topic: str, fault: Fault, detail: str) -> None:
        key = (topic, fault)
        if self.rejected[key] == 0:
            self.get_logger().error(
                f"rejected a command on {topic}: {fault.value} ({detail}); the last valid command holds"
            )
        self.rejected[key] += 1

    def on_thrust(self, message: Float64MultiArray) -> None:
        verdict = validate_thrust(message.data, self.thrust.size)
        if verdict.fault is not None:
            self.reject("thrusters/command", verdict.fault, verdict.detail)
            return
        with self.commands_lock:
            self.thrust = verdict.values
        self.gate.arrived("thrusters/command", None)

    def _on_efforts(self, topic: str, message: JointState, joints: list[str]) -> np.ndarray | None:
        verdict = validate_efforts(list(message.name), list(message.effort), joints)
        if verdict.fault is not None:
            self.reject(topic, verdict.fault, verdict.detail)
            return None
        return verdict.values

    def on_arm(self, message: JointState) -> None:
        values = self._on_efforts("arm/command", message, ARM_JOINTS)
        if values is None:
            return
        with self.commands_lock:
            self.arm_effort = values
        self.gate.arrived("arm/command", message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec)

    def on_gripper(self, message: JointState) -> None:
        values = self._on_efforts("gripper/command", message, FINGER_JOINTS)
        if values is None:
            return
        with self.commands_lock:
            self.gripper_effort = values
        self.gate.arrived("gripper/command", message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec)

    # -- publishing one tick ---------------------------------------------------------------------
    def time_ns(self) -> int:
        return round(self.model.time * 1e9)

    def imu_kinematics(self) -> ImuKinematics:
        placement = self.model.frame_placement("imu_link")
        return ImuKinematics(self.model.time, placement[:3, :3], self.model.frame_velocity("imu_link")[:3])

    def publish_tick_sensors(self, now: int) -> None:
        """Everything of the tick except joint_states."""
        model, due = self.model, {name: s.due(self.model.time) for name, s in self.schedules.items()}
        self.clock_pub.publish(Clock(clock=msgs.stamp(now)))
        vehicle = model.vehicle_state()
        rotation = msgs.quaternion_to_matrix(vehicle.orientation)
        if due["imu"]:
            kinematics = self.imu_kinematics()
            if self.imu_previous is None:  # the first sample: instantaneous values
                acceleration, _ = model.vehicle_acceleration()
                rate, specific_force = (
                    vehicle.angular_velocity,
                    acceleration + rotation.T @ np.array([0.0, 0.0, self.gravity]),
                )
            else:
                rate, specific_force = strapdown_means(self.imu_previous, kinematics, self.gravity)
            self.imu_previous = kinematics
            sample = self.imu.sample(vehicle.orientation, rate, specific_force, self.rng)
            message = Imu()
            message.header.stamp, message.header.frame_id = msgs.stamp(now), "imu_link"
            message.orientation = msgs.quaternion(sample.orientation)
            message.angular_velocity = msgs.vector(sample.angular_velocity)
            message.linear_acceleration = msgs.vector(sample.linear_acceleration)
            (
                message.orientation_covariance,
                message.angular_velocity_covariance,
                message.linear_acceleration_covariance,
            ) = self.imu_covariances
            self.imu_pub.publish(message)
        if due["pressure"]:
            sensor_z = model.frame_placement("pressure_link")[2, 3]
            pressure, variance = absolute_pressure(
                self.scenario.depth_of(sensor_z), self.rho, self.hydrostatic_gravity, self.pressure_config, self.rng
            )
            message = FluidPressure(fluid_pressure=pressure, variance=variance)
            message.header.stamp, message.header.frame_id = msgs.stamp(now), "pressure_link"
            self.pressure_pub.publish(message)
        if due["dvl"]:
            linear = vehicle.linear_velocity + np.cross(vehicle.angular_velocity, self.dvl_offset)
            altitude = model.frame_placement("dvl_link")[2, 3] - self.scenario.floor_z
            measured = dvl_velocity(linear, altitude, self.dvl_config, self.rng)
            if measured is not None:
                message = TwistWithCovarianceStamped()
                message.header.stamp, message.header.frame_id = msgs.stamp(now), "dvl_link"
                message.twist.twist.linear = msgs.vector(measured)
                covariance = np.zeros((6, 6))
                covariance[:3, :3] = np.eye(3) * self.dvl_config.velocity_sigma**2
                covariance[3:, 3:] = -np.eye(3)  # angular velocity: not measured
                message.twist.covariance = list(covariance.ravel())
                self.dvl_pub.publish(message)
        if due["gps"]:
            fix = gps_fix(model.frame_placement("gps_link")[:3, 3], self.scenario.surface_z, self.gps_config, self.rng)
            message = NavSatFix()
            message.header.stamp, message.header.frame_id = msgs.stamp(now), "gps_link"
            message.status.service = NavSatStatus.SERVICE_GPS
            if fix.has_fix:
                message.status.status = NavSatStatus.STATUS_FIX
                message.latitude, message.longitude, message.altitude = fix.latitude, fix.longitude, fix.altitude
                message.position_covariance = list(fix.covariance.ravel())
                message.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
            else:
                message.status.status = NavSatStatus.STATUS_NO_FIX
                message.latitude = message.longitude = message.altitude = float("nan")
                message.position_covariance_type = NavSatFix.COVARIANCE_TYPE_UNKNOWN
            self.gps_pub.publish(message)
        if due["wrench"]:
            for publisher, finger, wrench in zip(self.wrench_pubs, FINGERS, model.fingertip_wrenches(), strict=True):
                message = WrenchStamped()
                message.header.stamp, message.header.frame_id = msgs.stamp(now), f"{finger}_tip"
                message.wrench.force = msgs.vector(wrench[:3])
                message.wrench.torque = msgs.vector(wrench[3:])
                publisher.publish(message)
        if due["camera"]:
            self.publish_camera(now)
        if due["ground_truth"]:
            self.gt_odom_pub.publish(msgs.odometry(now, "world", "base_link", vehicle, message=self.gt_odom))
            self.gt_object_pub.publish(
                msgs.odometry(now, "world", "object", model.object_state(), twist_in_world=True, message=self.gt_object)
            )
            self.gt_contacts_pub.publish(msgs.contact_array(now, "world", model.contacts(), message=self.gt_contacts))
        if due["markers"]:
            self.markers_pub.publish(self.scene_markers.build(now))
        self.joint_states_due = due["joint_states"]

    def camera_scene(self) -> Scene:
        model = self.model
        fingers = [
            (
                model.frame_placement(f"{finger}_base")[:3, 3],
                model.frame_placement(f"{finger}_link_2")[:3, 3],
                model.frame_placement(f"{finger}_distal")[:3, 3],
            )
            for finger in FINGERS
        ]
        gripper = model.robot["gripper"]
        return Scene(
            camera_pose=model.frame_placement("camera_optical"),
            floor_z=self.scenario.floor_z,
            object_pose=model.frame_placement("object"),
            object_radius=self.object.radius,
            object_half_length=0.5 * self.object.length,
            fingers=fingers,
            phalanx_radius=float(gripper["phalanx_radius"]),
            fingertip_radius=float(gripper["fingertip_radius"]),
        )

    def publish_camera(self, now: int) -> None:
        pixels = self.renderer.render(self.camera_scene(), self.rng)
        self.image_pub.publish(msgs.image(now, "camera_optical", pixels))
        c = self.camera_config
        self.info_pub.publish(msgs.camera_info(now, "camera_optical", c.width, c.height, c.intrinsics()))

    def publish_joint_states(self, now: int) -> None:
        model = self.model
        self.joint_pub.publish(
            msgs.joint_state(
                now, model.joint_names, model.joint_positions(), model.joint_velocities(), model.applied_effort()
            )
        )

    # -- diagnostics -----------------------------------------------------------------------------
    def publish_diagnostics(self) -> None:
        wall = time.monotonic()
        last_wall, last_sim = self.last_diagnostics
        if wall - last_wall < self.diagnostics_period:
            return
        rtf = (self.model.time - last_sim) / max(wall - last_wall, 1e-9)
        self.last_diagnostics = (wall, self.model.time)
        status = DiagnosticStatus(name="iauv_sim: simulator", hardware_id="iauv_sim")
        problems = self.gate.missed_ticks + sum(self.rejected.values())
        status.level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        status.message = f"{self.gate.missed_ticks} missed ticks, {sum(self.rejected.values())} rejected commands"
        values = {
            "stepping": self.stepping,
            "sim_time": f"{self.model.time:.3f}",
            "ticks": str(self.ticks),
            "answered_ticks": str(self.gate.answered_ticks),
            "missed_ticks": str(self.gate.missed_ticks),
            "real_time_factor": f"{rtf:.3f}",
        }
        for (topic, fault), count in sorted(self.rejected.items(), key=lambda item: (item[0][0], item[0][1].name)):
            values[f"rejected {topic}: {fault.value}"] = str(count)
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = msgs.stamp(self.time_ns())
        self.diagnostics_pub.publish(array)

    # -- stepping --------------------------------------------------------------------------------
    def wait_for_peers(self) -> None:
        """Lockstep: hold the first tick until every lockstep topic has a publisher."""
        if not (self.stepping == "lockstep" and bool(self.settings["lockstep_wait_for_peers"])):
            return
        waited = time.monotonic()
        while self.context.ok() and not self.stop_requested.is_set():
            missing = [t for t in self.gate.topics if self.count_publishers(self.resolve_topic_name(t)) == 0]
            if not missing:
                break
            if time.monotonic() - waited > 5.0:
                self.get_logger().info(f"waiting for controllers to publish on {', '.join(missing)}")
                waited = time.monotonic()
            time.sleep(0.02)
        time.sleep(float(self.settings["startup_settle"]))

    def advance(self) -> None:
        with self.commands_lock:
            effort = np.concatenate([self.arm_effort, self.gripper_effort])
            thrust = self.thrust.copy()
        self.model.set_commands(thrust, effort)
        self.model.advance(self.period)
        self.ticks += 1

    def run(self, until: float | None = None) -> None:
        """Step until shutdown (or sim time `until` [s], or stop()); publishing into a context that a
        signal has just shut down ends the loop."""
        try:
            self.step_until(until)
        except RCLError:
            if self.context.ok():
                raise

    def stop(self) -> None:
        self.stop_requested.set()

    def step_until(self, until: float | None) -> None:
        self.wait_for_peers()
        wall_start = time.monotonic()
        factor = float(self.settings["realtime_factor"])
        while self.context.ok() and not self.stop_requested.is_set():
            if until is not None and self.model.time >= until - 0.5 * self.period:
                break
            now = self.time_ns()
            self.publish_tick_sensors(now)
            if self.stepping == "lockstep":
                self.gate.open(now)
                if self.joint_states_due:
                    self.publish_joint_states(now)
                missing = self.gate.wait()
                count = self.gate.missed_ticks
                if missing and (count in (1, 10, 100) or count % 1000 == 0):
                    self.get_logger().warning(
                        f"tick at {self.model.time:.2f} s missed (no command on {', '.join(missing)}); "
                        f"{self.gate.missed_ticks} missed so far, holding the last commands"
                    )
            else:
                if self.joint_states_due:
                    self.publish_joint_states(now)
                delay = wall_start + (self.model.time + self.period) / factor - time.monotonic()
                if delay > 0.0:
                    time.sleep(delay)
            self.advance()
            self.publish_diagnostics()


def spin_in_background(node: Node) -> tuple[SingleThreadedExecutor, threading.Thread]:
    """Serve the node's subscriptions in a thread while the stepping loop runs."""
    executor = SingleThreadedExecutor()
    executor.add_node(node)

    def spin() -> None:
        with contextlib.suppress(ExternalShutdownException):
            executor.spin()

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    return executor, thread


def main(args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    node: Simulator | None = None
    spinner: tuple[SingleThreadedExecutor, threading.Thread] | None = None
    try:
        node = Simulator()
        spinner = spin_in_background(node)
        node.run()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as error:
        if node is None:
            rclpy.logging.get_logger("simulator").fatal(f"bad configuration: {error}")
            raise SystemExit(2) from error
        raise
    finally:
        if spinner is not None:
            # stop the executor thread before the node goes: a thread still inside rclpy at exit aborts
            spinner[0].shutdown()
            spinner[1].join(timeout=5.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
