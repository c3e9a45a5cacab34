"""The simulator node: the simulator side of the simulator <-> stack contract (docs/interfaces.md).

Thin: parameters, topics, conversions and timing. The physics is iauv_sim.physics, the sensors
iauv_sim.sensors, which command answers which tick iauv_sim.command_gate, the command checks
iauv_sim.commands, the messages iauv_sim.ros_messages.

Each tick k (sim time k * control_period) publishes /clock, the controller-facing sensors due at the
tick (IMU, pressure, DVL, GPS, fingertip wrenches) and then joint_states, the tick itself; everything
else (the camera's image and info, ground truth, /tf, scene markers, diagnostics) follows, off the
path that closes the loop. Lockstep then waits for the tick's commands; realtime sleeps until the
wall instant of the next tick. Then the commands are applied and the physics steps one tick.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TwistWithCovarianceStamped, WrenchStamped
from iauv_common import contract
from iauv_common.contract import ARM_JOINTS, CONTRACT_VERSION, FINGER_JOINTS, FINGERS
from iauv_common.geometry import homogeneous, position_and_quaternion, rotation_about
from iauv_common.parameter_files import package_defaults
from iauv_common.ros.conversions import (
    odometry,
    refill_transform,
    stamp_of,
    to_stamp,
    transform_of_matrix,
    transform_stamped,
)
from iauv_common.ros.lean_node import LeanNode
from iauv_common.ros.parameters import node_config
from iauv_common.ros.qos import LATCHED, LATCHED_PER_PUBLISHER, LIVELINESS_WATCH, RELIABLE, SENSOR
from iauv_common.ros.spinning import (
    flush_publishers,
    init_node_process,
    report_configuration_error,
    spin_in_background,
)
from iauv_common.validation import ConfigurationError
from nav_msgs.msg import Odometry
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException
from rclpy.publisher import Publisher
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, FluidPressure, Image, Imu, JointState, NavSatFix
from std_msgs.msg import Float64MultiArray, String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from iauv_msgs.msg import ContactArray, Readiness, SimulatorInfo, ThrusterCommand
from iauv_sim import ros_messages as msgs
from iauv_sim.actuation_delay import ActuationDelay
from iauv_sim.command_gate import ARM, GRIPPER, THRUSTERS, CommandGate
from iauv_sim.commands import Fault, validate_efforts, validate_thrust
from iauv_sim.config import SimulatorParameters, rate_parameters
from iauv_sim.frame_tree import edge_transforms, joint_edges, links_of
from iauv_sim.physics.model import Evaluation, IAUVModel
from iauv_sim.ros_messages import diagonal_covariance
from iauv_sim.scenario import build_scenario, place_initial_state
from iauv_sim.scene_markers import SceneMarkers
from iauv_sim.sensors.camera import CameraRenderer, Scene, intrinsics
from iauv_sim.sensors.measurements import Imu as ImuModel
from iauv_sim.sensors.measurements import ImuKinematics, absolute_pressure, dvl_velocity, gps_fix, strapdown_means
from iauv_sim.sensors.schedule import RateSchedule

ACTUATOR_OF_TOPIC = {contract.THRUST_COMMAND: THRUSTERS, contract.ARM_COMMAND: ARM, contract.GRIPPER_COMMAND: GRIPPER}


def defaults() -> dict:
    """The simulator's parameter files: scenario.yaml, iauv.yaml (robot.*), iauv_common's object.yaml (object.*)."""
    return (
        package_defaults("iauv_sim", "scenario")
        | package_defaults("iauv_sim", "iauv")
        | package_defaults("iauv_common", "object")
    )


class Simulator(LeanNode):
    """The I-AUV, the object and the sea floor, with the paper's sensors, stepped in lockstep or real time."""

    def __init__(self, **node_options: object) -> None:
        super().__init__("simulator", **node_options)
        self.config = c = node_config(self, SimulatorParameters, defaults())
        if c.object.shape != "cylinder":
            raise ConfigurationError(["object.shape: the simulator's contact model handles cylinders only"])
        self.period_ns = c.period_ns
        self.scenario = build_scenario(c.scenario, c.physics, c.object)
        self.model = IAUVModel(c.robot, c.object, self.scenario.physics, model_error=c.scenario.model_error)
        self.model.steps_for(c.control_period)  # the control period must be a whole number of steps
        place_initial_state(self.model, self.scenario)
        self.rng = np.random.default_rng(c.seed)
        sensors = c.sensors
        self.stamp_offset_ns = round(sensors.stamp_offset * 1e9)
        self.imu = ImuModel(sensors.imu)
        self.imu_previous: ImuKinematics | None = None
        self.imu_covariances = tuple(
            diagonal_covariance(sigma)
            for sigma in (sensors.imu.orientation_sigma, sensors.imu.gyro_sigma, sensors.imu.accel_sigma)
        )
        self.renderer = CameraRenderer(sensors.camera, c.object.markers)
        self.intrinsics = intrinsics(sensors.camera)
        names = {"sensors.gps.rate": "gps", "sensors.pressure.rate": "pressure", "sensors.imu.rate": "imu"}
        names |= {"sensors.dvl.rate": "dvl", "sensors.wrench.rate": "wrench", "sensors.camera.rate": "camera"}
        names |= {"markers_rate": "markers", "ground_truth_rate": "ground_truth"}
        self.schedules = {names[k]: RateSchedule(rate, self.period_ns) for k, rate in rate_parameters(c).items()}
        self.scene_markers = SceneMarkers(self.model, self.scenario.floor_z)
        self.gravity = c.robot.gravity if c.physics.gravity else 0.0
        self.dvl_offset = np.asarray(c.robot.sensors.dvl_position, dtype=float)
        self.gate = CommandGate(
            [ACTUATOR_OF_TOPIC[t] for t in c.lockstep_commands],
            c.lockstep_timeout,
            c.lockstep_first_timeout,
            c.lockstep_live_timeout,
            round(c.command_timeout * 1e9),
            self.period_ns,
            c.control_period / c.realtime_factor,
            realtime=c.stepping == "realtime",
        )
        self.actuation_delay: ActuationDelay[dict[str, np.ndarray | None]] = ActuationDelay(c.actuation_delay)
        self.rejected: dict[tuple[str, Fault], int] = {}
        self.hold: dict[str, np.ndarray] = {}  # joint positions an actuator in its safe state holds
        self.tick = 0
        self.stack_ready: Readiness | None = None
        self.recorded: dict[str, frozenset[str]] = {}  # a recorder's node name -> the topics it records
        self.stop_requested = threading.Event()
        self.last_diagnostics = (time.monotonic(), 0)
        self.warned_publishers: set[str] = set()
        self.gt_odom, self.gt_object, self.gt_contacts = Odometry(), Odometry(), ContactArray()
        edges = joint_edges(self.model.description.urdf)
        self.fixed_edges = tuple(e for e in edges if e.fixed)
        self.moving_edges = tuple(e for e in edges if not e.fixed)
        self.moving_links = links_of(self.moving_edges)
        frames = [(contract.WORLD, contract.GROUND_TRUTH_BASE), (contract.WORLD, contract.OBJECT)]
        frames += [(e.parent, e.child) for e in self.moving_edges]
        identity = np.array([0.0, 0.0, 0.0, 1.0])  # (x, y, z, w): filled in at each tick
        self.true_tf = TFMessage(transforms=[transform_stamped(0, *f, np.zeros(3), identity) for f in frames])

        self.clock_pub = self.create_publisher(Clock, contract.CLOCK, RELIABLE)
        self.gps_pub = self.create_publisher(NavSatFix, contract.GPS, SENSOR)
        self.pressure_pub = self.create_publisher(FluidPressure, contract.PRESSURE, SENSOR)
        self.imu_pub = self.create_publisher(Imu, contract.IMU, SENSOR)
        self.dvl_pub = self.create_publisher(TwistWithCovarianceStamped, contract.DVL, SENSOR)
        self.wrench_pubs = [self.create_publisher(WrenchStamped, t, SENSOR) for t in contract.WRENCH_TOPICS]
        # joint_states is the tick: reliable, so that no reader that asks for reliable delivery misses one
        self.joint_pub = self.create_publisher(JointState, contract.JOINT_STATES, RELIABLE)
        self.image_pub = self.create_publisher(Image, contract.IMAGE, SENSOR)
        self.info_pub = self.create_publisher(CameraInfo, contract.CAMERA_INFO, SENSOR)
        self.description_pub = self.create_publisher(String, contract.ROBOT_DESCRIPTION, LATCHED)
        self.simulator_info_pub = self.create_publisher(SimulatorInfo, contract.SIMULATOR_INFO, LATCHED)
        # Ground truth is reliable so that bags hold every sample.
        self.gt_odom_pub = self.create_publisher(Odometry, contract.GROUND_TRUTH_ODOM, RELIABLE)
        self.gt_object_pub = self.create_publisher(Odometry, contract.GROUND_TRUTH_OBJECT, RELIABLE)
        self.gt_contacts_pub = self.create_publisher(ContactArray, contract.GROUND_TRUTH_CONTACTS, RELIABLE)
        self.markers_pub = self.create_publisher(MarkerArray, contract.SCENE_MARKERS, RELIABLE)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, contract.DIAGNOSTICS, RELIABLE)
        self.tf_pub = self.create_publisher(TFMessage, contract.TF, RELIABLE)
        self.tf_static_pub = self.create_publisher(TFMessage, contract.TF_STATIC, LATCHED)
        self.create_subscription(Float64MultiArray, contract.THRUST_COMMAND, self.on_thrust, RELIABLE)
        self.create_subscription(ThrusterCommand, contract.THRUST_COMMAND_STAMPED, self.on_thrust_stamped, RELIABLE)
        self.create_subscription(JointState, contract.ARM_COMMAND, self.on_arm, RELIABLE)
        self.create_subscription(JointState, contract.GRIPPER_COMMAND, self.on_gripper, RELIABLE)
        for topic, actuator in (*ACTUATOR_OF_TOPIC.items(), (contract.THRUST_COMMAND_STAMPED, THRUSTERS)):
            self.watch_liveliness(topic, actuator)
        self.create_subscription(Readiness, contract.STACK_READY, self.on_stack_ready, LATCHED)
        self.create_subscription(Readiness, contract.NODE_READY, self.on_node_ready, LATCHED_PER_PUBLISHER)
        self.description_pub.publish(String(data=self.model.description.urdf))
        self.simulator_info_pub.publish(self.simulator_info())
        self.tf_static_pub.publish(self.static_transforms())
        self.get_logger().info(
            f"simulator ready: contract v{CONTRACT_VERSION}, {c.stepping} stepping, {c.control_period * 1e3:g} ms "
            f"ticks, {c.physics.scheme} at {c.physics.step:g} s, seed {c.seed}"
        )

    def simulator_info(self) -> SimulatorInfo:
        c = self.config
        info = SimulatorInfo(
            contract_version=CONTRACT_VERSION,
            name="iauv_sim",
            stepping=c.stepping,
            control_period_ns=self.period_ns,
            realtime_factor=c.realtime_factor,
            session=time.time_ns(),
        )
        info.published_topics = sorted({publisher.topic_name for publisher in self.publishers})
        return info

    # -- commands --------------------------------------------------------------------------------
    def static_transforms(self) -> TFMessage:
        """The URDF's fixed joints and world -> world_ned, once (robot_state_publisher's /tf_static)."""
        links = links_of(self.fixed_edges)
        placements = dict(zip(links, self.model.core.frame_placements(list(links)), strict=True))
        ned = homogeneous(rotation_about("x", np.pi), [0.0, 0.0, 0.0])
        transforms = [transform_of_matrix(0, contract.WORLD, contract.WORLD_NED, ned)]
        for edge, matrix in zip(self.fixed_edges, edge_transforms(self.fixed_edges, placements), strict=True):
            transforms.append(transform_of_matrix(0, edge.parent, edge.child, matrix))
        return TFMessage(transforms=transforms)

    def true_transforms(self, now: int) -> TFMessage:
        """The true vehicle (world -> ground_truth/base_link), the object and the moving joints, in the
        message kept for them (`true_tf`: its frames set once, the rest filled in at each tick)."""
        model = self.model
        placements = dict(zip(self.moving_links, model.core.frame_placements(list(self.moving_links)), strict=True))
        v, o = model.vehicle_state(), model.object_state()
        stamp = to_stamp(now)
        vehicle, obj, *joints = self.true_tf.transforms
        refill_transform(vehicle, stamp, v.position, v.orientation)
        refill_transform(obj, stamp, o.position, o.orientation)
        for message, matrix in zip(joints, edge_transforms(self.moving_edges, placements), strict=True):
            refill_transform(message, stamp, *position_and_quaternion(matrix))
        return self.true_tf

    def reject(self, topic: str, fault: Fault, detail: str) -> None:
        key = (topic, fault)
        if key not in self.rejected:
            self.get_logger().error(f"rejected a command on {topic}: {fault.value} ({detail})")
        self.rejected[key] = self.rejected.get(key, 0) + 1

    def on_thrust(self, message: Float64MultiArray) -> None:
        verdict = validate_thrust(message.data, self.model.core.num_thrusters)
        if verdict.fault is not None:
            self.reject(contract.THRUST_COMMAND, verdict.fault, verdict.detail)
        else:
            self.gate.offer(THRUSTERS, None, verdict.values)

    def on_thrust_stamped(self, message: ThrusterCommand) -> None:
        verdict = validate_thrust(message.thrust, self.model.core.num_thrusters)
        if verdict.fault is not None:
            self.reject(contract.THRUST_COMMAND_STAMPED, verdict.fault, verdict.detail)
        else:
            self.gate.offer(THRUSTERS, stamp_of(message), verdict.values)

    def _on_efforts(self, topic: str, actuator: str, message: JointState, joints: tuple[str, ...]) -> None:
        verdict = validate_efforts(list(message.name), list(message.effort), joints)
        if verdict.fault is not None:
            self.reject(topic, verdict.fault, verdict.detail)
        else:
            self.gate.offer(actuator, stamp_of(message), verdict.values)

    def on_arm(self, message: JointState) -> None:
        self._on_efforts(contract.ARM_COMMAND, ARM, message, ARM_JOINTS)

    def on_gripper(self, message: JointState) -> None:
        self._on_efforts(contract.GRIPPER_COMMAND, GRIPPER, message, FINGER_JOINTS)

    def watch_liveliness(self, topic: str, actuator: str) -> None:
        """A reader of `topic` for the liveliness of its writers only (iauv_common.ros.qos.LIVELINESS_WATCH:
        it matches the writers that offer a lease); the messages it takes, raw, are dropped."""
        kind = {contract.THRUST_COMMAND: Float64MultiArray, contract.THRUST_COMMAND_STAMPED: ThrusterCommand}
        self.create_subscription(
            kind.get(topic, JointState),
            topic,
            lambda _: None,
            LIVELINESS_WATCH,
            raw=True,
            # no word on a writer that offers no lease: the command subscription above takes its commands
            event_callbacks=SubscriptionEventCallbacks(
                liveliness=lambda info: self.on_liveliness(actuator, topic, info.alive_count > 0),
                use_default_callbacks=False,
            ),
        )

    def on_liveliness(self, actuator: str, topic: str, live: bool) -> None:
        """A writer of `topic` became alive, or the last one lost its liveliness (a process that died or
        stalled longer than a lease): logged, since it changes how long a lockstep tick waits."""
        self.gate.set_live(actuator, topic, live)
        if live:
            self.get_logger().info(f"the command writer of {topic} is alive by liveliness")
        else:
            self.get_logger().warning(f"no command writer of {topic} is alive by liveliness any more")

    def on_stack_ready(self, message: Readiness) -> None:
        self.stack_ready = message

    def on_node_ready(self, message: Readiness) -> None:
        if message.recorded_topics:
            self.recorded[message.node] = frozenset(message.recorded_topics)

    # -- publishing one tick ---------------------------------------------------------------------
    def sensor_stamp(self, now: int) -> int:
        return max(now - self.stamp_offset_ns, 0)

    def imu_sample(self, now: int, evaluation: Evaluation) -> msgs.ImuSample:
        """The IMU's means over the sample period that ends now; the first sample (there is no period
        before it) reports the instantaneous rate and specific force."""
        model = self.model
        vehicle = model.vehicle_state()
        placement = model.frame_placement(contract.IMU_FRAME)
        kinematics = ImuKinematics(now * 1e-9, placement[:3, :3], model.frame_velocity(contract.IMU_FRAME)[:3])
        if self.imu_previous is None:
            rate = vehicle.angular_velocity
            gravity = placement[:3, :3].T @ np.array([0.0, 0.0, self.gravity])
            specific_force = evaluation.vehicle_linear_acceleration + gravity
        else:
            rate, specific_force = strapdown_means(self.imu_previous, kinematics, self.gravity)
        self.imu_previous = kinematics
        return self.imu.sample(vehicle.orientation, rate, specific_force, self.rng)

    def publish_tick(self, now: int, due: dict[str, bool], evaluation: Evaluation) -> None:
        """/clock, the controller-facing sensors due at the tick, then joint_states (the tick)."""
        model, c = self.model, self.config
        stamp = self.sensor_stamp(now)
        self.clock_pub.publish(Clock(clock=to_stamp(now)))
        if due["imu"]:
            sample = self.imu_sample(now, evaluation)
            self.imu_pub.publish(msgs.imu(stamp, contract.IMU_FRAME, sample, self.imu_covariances))
        if due["pressure"]:
            sensor_z = model.frame_placement(contract.PRESSURE_FRAME)[2, 3]
            pascal, variance = absolute_pressure(
                self.scenario.depth_of(sensor_z), c.robot.water_density, c.robot.gravity, c.sensors.pressure, self.rng
            )
            self.pressure_pub.publish(msgs.pressure(stamp, contract.PRESSURE_FRAME, pascal, variance))
        if due["dvl"]:
            vehicle = model.vehicle_state()
            linear = vehicle.linear_velocity + np.cross(vehicle.angular_velocity, self.dvl_offset)
            altitude = model.frame_placement(contract.DVL_FRAME)[2, 3] - self.scenario.floor_z
            measured = dvl_velocity(linear, altitude, c.sensors.dvl, self.rng)
            if measured is not None:
                self.dvl_pub.publish(msgs.dvl(stamp, contract.DVL_FRAME, measured, c.sensors.dvl.velocity_sigma))
        if due["gps"]:
            antenna = model.frame_placement(contract.GPS_FRAME)[:3, 3]
            fix = gps_fix(antenna, self.scenario.surface_z, c.sensors.gps, self.rng)
            self.gps_pub.publish(msgs.gps(stamp, contract.GPS_FRAME, fix))
        if due["wrench"]:
            for publisher, finger, wrench in zip(self.wrench_pubs, FINGERS, evaluation.fingertip_wrenches, strict=True):
                publisher.publish(msgs.wrench(stamp, contract.fingertip_frame(finger), wrench))
        self.gate.open(now)  # before the tick goes out: an answer may come back before publish() returns
        self.joint_pub.publish(
            msgs.joint_state(
                now, model.joint_names, model.joint_positions(), model.joint_velocities(), model.applied_effort()
            )
        )

    def publish_off_path(self, now: int, due: dict[str, bool], evaluation: Evaluation) -> None:
        """What the loop does not wait for: camera image and info, ground truth, markers, diagnostics."""
        model = self.model
        if due["camera"] and not self.config.sensors.camera.out(now * 1e-9):
            stamp = self.sensor_stamp(now)
            pixels = self.renderer.render(self.camera_scene(), self.rng)
            self.image_pub.publish(msgs.image(stamp, contract.CAMERA_OPTICAL, pixels))
            camera = self.config.sensors.camera
            self.info_pub.publish(
                msgs.camera_info(stamp, contract.CAMERA_OPTICAL, camera.width, camera.height, self.intrinsics)
            )
        if due["ground_truth"]:
            v = model.vehicle_state()
            self.gt_odom_pub.publish(
                odometry(
                    now,
                    contract.WORLD,
                    contract.BASE_LINK,
                    v.position,
                    v.orientation,
                    v.linear_velocity,
                    v.angular_velocity,
                    self.gt_odom,
                )
            )
            o = model.object_state()
            rotation = model.frame_placement(contract.OBJECT)[:3, :3]
            self.gt_object_pub.publish(
                odometry(
                    now,
                    contract.WORLD,
                    contract.OBJECT,
                    o.position,
                    o.orientation,
                    rotation @ o.linear_velocity,
                    rotation @ o.angular_velocity,
                    self.gt_object,
                )
            )
            self.gt_contacts_pub.publish(
                msgs.contact_array(now, contract.WORLD, evaluation.contacts, message=self.gt_contacts)
            )
            self.tf_pub.publish(self.true_transforms(now))
        if due["markers"]:
            self.markers_pub.publish(self.scene_markers.build(now, evaluation.contacts))
        self.publish_diagnostics(now)

    def camera_scene(self) -> Scene:
        frames = [contract.CAMERA_OPTICAL, contract.OBJECT]
        for finger in FINGERS:
            frames += [contract.finger_base_frame(finger), f"{finger}_link_2", contract.distal_frame(finger)]
        placements = self.model.core.frame_placements(frames)
        gripper = self.config.robot.gripper
        return Scene(
            camera_pose=placements[0],
            floor_z=self.scenario.floor_z,
            object_pose=placements[1],
            object_radius=self.config.object.radius,
            object_half_length=0.5 * self.config.object.length,
            fingers=[tuple(placements[2 + 3 * k + j][:3, 3] for j in range(3)) for k in range(len(FINGERS))],
            phalanx_radius=gripper.phalanx_radius,
            fingertip_radius=gripper.fingertip_radius,
        )

    # -- diagnostics -----------------------------------------------------------------------------
    def timing_values(self) -> dict[str, str]:
        """The diagnostics' key-value pairs (docs/interfaces.md, "Diagnostics")."""
        timing = self.gate.timing()
        values = {
            "contract_version": str(CONTRACT_VERSION),
            "stepping": self.config.stepping,
            "sim_time": f"{self.tick * self.period_ns * 1e-9:.3f}",
            "ticks": str(timing["ticks"]),
            "unanswered_ticks": str(timing["unanswered_ticks"]),
            "ticks_answered_in_time": str(timing["ticks_answered_in_time"]),
            "ticks_answered_within_a_period": str(timing["ticks_answered_within_a_period"]),
            "silent": ", ".join(timing["silent"]),
            "live": ", ".join(timing["live"]),
            "safe_state": ", ".join(self.gate.in_safe_state(self.tick * self.period_ns)),
        }
        for name in ("latency", "age", "jitter"):
            for key, value in timing[name].items():
                values[f"command_{name}_{key}_ms" if name != "jitter" else f"tick_jitter_{key}_ms"] = (
                    f"{value * 1e3:.3f}"
                )
        for key, count in timing["refused"].items():
            values[f"refused {key}"] = str(count)
        for (topic, fault), count in sorted(self.rejected.items(), key=lambda item: (item[0][0], item[0][1].name)):
            values[f"rejected {topic}: {fault.value}"] = str(count)
        for topic in (
            contract.THRUST_COMMAND,
            contract.THRUST_COMMAND_STAMPED,
            contract.ARM_COMMAND,
            contract.GRIPPER_COMMAND,
        ):
            publishers = self.count_publishers(self.resolve_topic_name(topic))
            if publishers > 1:
                values[f"publishers {topic}"] = str(publishers)
        return values

    def publish_final_diagnostics(self) -> None:
        """The diagnostics of every tick stepped, however soon after the last ones: what the process
        publishes before it goes (docs/interfaces.md, "Diagnostics")."""
        self.publish_diagnostics(self.tick * self.period_ns, final=True)

    def publish_diagnostics(self, now: int, final: bool = False) -> None:
        """The diagnostics at `now` [ns of sim time], if they are due at diagnostics_rate or `final`
        (marked so: the simulator's last, as it stops)."""
        wall = time.monotonic()
        last_wall, last_tick = self.last_diagnostics
        if not final and wall - last_wall < 1.0 / self.config.diagnostics_rate:
            return
        values = self.timing_values()
        if final:
            values[contract.FINAL_DIAGNOSTICS_KEY] = "true"
        values["real_time_factor"] = (
            f"{(self.tick - last_tick) * self.period_ns * 1e-9 / max(wall - last_wall, 1e-9):.3f}"
        )
        self.last_diagnostics = (wall, self.tick)
        problems = [k for k in values if k.startswith(("rejected", "refused", "publishers"))]
        problems += ["safe state"] if values["safe_state"] else []
        status = DiagnosticStatus(name="iauv_sim: simulator", hardware_id="iauv_sim")
        status.level = DiagnosticStatus.WARN if problems or int(values["unanswered_ticks"]) else DiagnosticStatus.OK
        status.message = f"{values['unanswered_ticks']} unanswered ticks; " + (
            ", ".join(sorted(problems)) if problems else "no refused or rejected command"
        )
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = to_stamp(now)
        self.diagnostics_pub.publish(array)
        for key in problems:
            if key.startswith("publishers") and key not in self.warned_publishers:
                self.warned_publishers.add(key)
                self.get_logger().warning(f"{values[key]} nodes publish on {key.removeprefix('publishers ')}")

    # -- stepping --------------------------------------------------------------------------------
    def wait_for_start(self) -> None:
        """Before tick 0 (docs/interfaces.md, "Start-up"): the handshake, or contract v1's peers and settle."""
        c = self.config
        waited = time.monotonic()
        # each lockstep actuator's topics: the thrusters answer on either of theirs (v1 or v2)
        alternatives = {contract.THRUST_COMMAND: (contract.THRUST_COMMAND, contract.THRUST_COMMAND_STAMPED)}
        actuators = [[self.resolve_topic_name(t) for t in alternatives.get(a, (a,))] for a in c.lockstep_commands]
        while self.context.ok() and not self.stop_requested.is_set():
            handshake = c.startup == "handshake" or (
                c.startup == "auto" and self.count_publishers(self.resolve_topic_name(contract.STACK_READY)) > 0
            )
            if handshake and self.stack_ready is not None and self.stack_ready.ready:
                return
            missing = [t[0] for t in actuators if not any(self.count_publishers(name) for name in t)]
            if not handshake and (not c.lockstep_wait_for_peers or c.stepping == "realtime" or not missing):
                break
            if time.monotonic() - waited > 5.0:
                waiting = self.stack_ready.detail if handshake and self.stack_ready else ", ".join(missing)
                self.get_logger().info(f"waiting before the first tick for: {waiting or contract.STACK_READY}")
                waited = time.monotonic()
            time.sleep(0.02)
        settle_end = time.monotonic() + c.startup_settle
        while self.context.ok() and not self.stop_requested.is_set() and time.monotonic() < settle_end:
            if self.count_publishers(self.resolve_topic_name(contract.STACK_READY)) > 0 and c.startup == "auto":
                return self.wait_for_start()  # a v2 stack showed up during the settle
            time.sleep(0.02)
        if c.startup == "auto":
            self.get_logger().warning(
                f"no node publishes {contract.STACK_READY}: a contract v1 stack, started after {c.startup_settle} s"
            )

    def wait_for_matching(self, timeout: float = 5.0) -> None:
        """Before tick 0: until each publisher has matched every subscriber the graph shows for its
        topic, and the graph shows every recorder that says it records the topic. A reader matches a
        writer a little before the writer matches the reader, and a sample sent in between is lost to
        it: the stack's first fingertip forces once were, and tick 0 waited a second for them. The graph
        can lag as well: a recorder ready on its side once lost the first 0.52 s of four topics."""
        deadline = time.monotonic() + timeout
        while self.context.ok() and not self.stop_requested.is_set():
            behind = [p.topic_name for p in self.publishers if not self.matched_everyone(p.topic_name, p)]
            if not behind:
                return
            if time.monotonic() > deadline:
                self.get_logger().warning(f"starting with readers not matched yet on {', '.join(sorted(behind))}")
                return
            time.sleep(0.01)

    def matched_everyone(self, topic: str, publisher: Publisher) -> bool:
        """Whether `publisher` has matched every reader of `topic` the graph shows and the recorders name."""
        readers = self.get_subscriptions_info_by_topic(topic)
        if publisher.get_subscription_count() < len(readers):
            return False
        names = {"/".join((r.node_namespace.rstrip("/"), r.node_name)) for r in readers}
        return all(node in names for node, topics in self.recorded.items() if topic in topics)

    def apply(self, now: int, commands: dict[str, np.ndarray | None]) -> None:
        """The tick's commands, or the safe state of an actuator that has none."""
        model, safe = self.model, self.config.safe_state
        q, v = model.joint_positions(), model.joint_velocities()
        efforts = []
        for actuator, gains, joints in (
            (ARM, (safe.arm_stiffness, safe.arm_damping), slice(0, 7)),
            (GRIPPER, (safe.finger_stiffness, safe.finger_damping), slice(7, 13)),
        ):
            if commands[actuator] is not None:
                self.hold.pop(actuator, None)
                efforts.append(commands[actuator])
                continue
            if actuator not in self.hold:
                self.hold[actuator] = q[joints].copy()
                if now > 0:
                    self.get_logger().warning(f"{actuator}: no command for {self.config.command_timeout} s: holding")
            efforts.append(gains[0] * (self.hold[actuator] - q[joints]) - gains[1] * v[joints])
        thrust = commands[THRUSTERS]
        if thrust is None:
            thrust = np.zeros(model.core.num_thrusters)
            if THRUSTERS not in self.hold and now > 0:
                self.get_logger().warning(f"thrusters: no command for {self.config.command_timeout} s: zero thrust")
            self.hold[THRUSTERS] = thrust
        else:
            self.hold.pop(THRUSTERS, None)
        model.set_commands(thrust, np.concatenate(efforts))

    def run(self, until: float | None = None) -> None:
        """Step until shutdown (or sim time `until` [s], or stop()); publishing into a context that a
        signal has just shut down ends the loop."""
        try:
            self.step_until(until)
        except Exception:
            if self.context.ok():
                raise

    def stop(self) -> None:
        self.stop_requested.set()

    def step_until(self, until: float | None) -> None:
        c = self.config
        if self.tick == 0:
            self.wait_for_start()
            self.wait_for_matching()
            self.get_logger().info("first tick: stepping")
        wall_start = time.monotonic() - self.tick * c.control_period / c.realtime_factor
        last_tick = None if until is None else round(until * 1e9) // self.period_ns
        while self.context.ok() and not self.stop_requested.is_set():
            if last_tick is not None and self.tick >= last_tick:
                break
            now = self.tick * self.period_ns
            due = {name: schedule.due(self.tick) for name, schedule in self.schedules.items()}
            evaluation = self.model.evaluation()
            self.publish_tick(now, due, evaluation)
            self.publish_off_path(now, due, evaluation)
            if c.stepping == "lockstep":
                waiting = time.monotonic()
                missing = self.gate.wait()
                if missing:
                    self.get_logger().warning(
                        f"tick at {now * 1e-9:.2f} s: no command from {', '.join(missing)} within "
                        f"{time.monotonic() - waiting:.1f} s; later ticks do not wait for it until it answers again"
                    )
            else:
                delay = wall_start + (self.tick + 1) * c.control_period / c.realtime_factor - time.monotonic()
                if delay > 0.0:
                    time.sleep(delay)
            self.apply(now, self.actuation_delay(self.gate.close(now)))
            self.model.advance(c.control_period)
            self.tick += 1


def main(args: list[str] | None = None, make: Callable[[], Simulator] = Simulator) -> None:
    """The simulator's process; `make` builds its node (a test's variant of the simulator)."""
    init_node_process(args)
    node: Simulator | None = None
    spinner = None
    try:
        node = make()
        spinner = spin_in_background(node)
        node.run()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ConfigurationError, ValueError) as error:
        if node is not None:
            raise
        problems = error.problems if isinstance(error, ConfigurationError) else [str(error)]
        report_configuration_error("simulator", ConfigurationError(problems))
        raise SystemExit(2) from None
    finally:
        if spinner is not None:
            # stop the executor thread before the node goes: a thread still inside rclpy at exit aborts
            spinner[0].shutdown()
            spinner[1].join(timeout=5.0)
        if node is not None:
            node.publish_final_diagnostics()
            flush_publishers([node])  # the last ticks and diagnostics reach a recorder that runs behind
            node.destroy_node()
        rclpy.try_shutdown()
