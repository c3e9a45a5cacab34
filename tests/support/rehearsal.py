"""A kinematic rehearsal of the mission: the vehicle on its speed profile, the arm exactly on its joint
references, the object where it is, perfect estimates. It runs the real arm reference (trajectories
and CLIK) and the real phase machine, so it tests the motion design (reach, timing, joint limits,
camera view) apart from the dynamics, in a second. The fingers are not simulated: a grip counts as
made `grip_delay` seconds after the grasping phase starts (by default when the fingers have closed and
squeezed), and the object is seen when in the field of
view within `max_range` (5 mm markers cover a few pixels at 1.7 m: the detection range of the real run)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from iauv_common.contract import ENDED_PHASES, Phase
from iauv_common.robot_model import RobotModel
from iauv_mission.phases import Observation, PhaseMachine, hand_measures

from iauv_control.arm_reference import ArmReference
from iauv_control.clik import Clik
from iauv_control.grasp_targets import GraspGeometry, grasp_geometry
from iauv_control.palm_correction import PalmCorrection
from iauv_control.trajectory import SpeedProfile
from iauv_perception.grasp_planner import plan_grasp
from iauv_perception.surfaces import cylinder
from tests.support.configuration import control, object_model, planner, robot_model, sequencer, simulator


@dataclass
class Rehearsal:
    phases: list[tuple[float, str, str]]
    final_phase: str
    clik_error: dict[str, float]  # largest |flange reference - FK(q_ref)| per phase [m]
    limit_margin: float  # smallest distance of a joint reference from its limit [rad]
    seen_until: float | None  # last time the object was in the camera's field of view [s]
    object_at_grasp: float | None = None  # object x minus shoulder x when grasping starts [m]
    grasp_offset: float = 0.0  # largest horizontal distance of the palm from its grasp pose while grasping [m]
    samples: list[dict] = field(default_factory=list)


def in_view(camera: pin.SE3, point: np.ndarray, horizontal_fov: float, aspect: float, max_range: float) -> bool:
    """The point in the field of view, at a range where the markers are big enough to be found."""
    p = camera.actInv(point)
    if not p[2] > 0.05 or np.linalg.norm(p) > max_range:
        return False
    half_w = math.tan(0.5 * horizontal_fov)
    return abs(p[0] / p[2]) <= half_w and abs(p[1] / p[2]) <= half_w * aspect


def default_grasp(robot: RobotModel) -> GraspGeometry:
    """The planner's grasp of the default object from its initial candidates, as fingertip and palm
    poses for `robot` (object frame)."""
    obj, settings = object_model(), planner()
    plan = plan_grasp(
        cylinder(obj.radius, obj.length), np.asarray(settings.initial_candidates, float).reshape(3, 3), settings
    )
    return grasp_geometry(plan.positions, plan.normals, robot.fingertip_radius, robot.fingers)


def rehearse(
    speed: float,
    arm_overrides: dict | None = None,
    phase_overrides: dict | None = None,
    object_xy: tuple[float, float] = (3.0, 0.45),
    object_z: float = -0.6,
    duration: float = 40.0,
    grip_delay: float | None = None,
    period: float = 0.01,
    max_range: float = 1.7,
) -> Rehearsal:
    # The settings a mission at this speed runs: above reference.grasp_design_speed the grasp's durations
    # shrink and the arm and the grip take control.yaml's above_design_speed values.
    cruise = {"cruise_speed": speed}
    config = control(reference=cruise, arm=arm_overrides or {})
    scale = config.reference.grasp_time_scale()
    if grip_delay is None:  # the fingers close from close_delay for close_time, then squeeze
        g = config.gripper.motion(scale)
        grip_delay = g.close_delay + g.close_time + g.squeeze_time
    robot = robot_model()
    motion = config.arm.motion(scale)
    correction = PalmCorrection(config.arm.palm_correction(), period)
    reference = ArmReference(robot, Clik(robot, config.arm.clik_gains(), "palm"), motion, period, correction)
    grasp = default_grasp(robot)
    machine = PhaseMachine(sequencer(reference=cruise, phases=phase_overrides or {}).phases)
    profile = SpeedProfile(speed, config.reference.acceleration_time, config.reference.jerk_fraction)
    world_from_object = pin.SE3(np.eye(3), np.array([object_xy[0], object_xy[1], object_z]))
    q = robot.configuration({f"arm_joint_{k + 1}": v for k, v in enumerate(motion.rest)})
    camera_info = simulator().sensors.camera
    fov, aspect = camera_info.horizontal_fov, camera_info.height / camera_info.width
    arm = [robot.q_index[f"arm_joint_{k}"] for k in range(1, 8)]
    lower, upper = robot.lower[arm], robot.upper[arm]
    errors: dict[str, float] = {}
    margin, seen_until, at_grasp, grasp_offset = float("inf"), None, None, 0.0
    samples = []
    machine.start(0.0)
    profile.start(0.0)
    seen_object = False
    for k in range(int(duration / period) + 1):
        now = k * period
        distance, surge, _ = profile.sample(now)
        world_from_base = pin.SE3(np.eye(3), np.array([distance, 0.0, 0.0]))
        twist = np.array([surge, 0.0, 0.0, 0.0, 0.0, 0.0])
        phase = machine.phase
        target = reference.update(
            now,
            phase,
            machine.phase_start,
            q,
            world_from_base,
            twist,
            world_from_object if seen_object else None,
            grasp,
        )
        q = target.q
        flange = robot.placement(q, "arm_flange")
        name = phase.name
        errors[name] = max(errors.get(name, 0.0), float(np.linalg.norm(flange.translation - target.flange.translation)))
        margin = min(margin, float(np.min(np.minimum(robot.arm_positions(q) - lower, upper - robot.arm_positions(q)))))
        camera = world_from_base * robot.placement_in_base(q, "camera_optical")
        visible = in_view(camera, world_from_object.translation, fov, aspect, max_range)
        if visible:
            seen_until = now
        palm_base = robot.placement_in_base(q, "palm")
        palm_in_object = world_from_object.actInv(world_from_base * palm_base)
        measures = hand_measures(palm_in_object, grasp, motion.safety_height)
        gripped = phase == Phase.GRASPING and now - machine.phase_start >= grip_delay
        if phase == Phase.GRASPING and reference.turned is not None:
            offset = palm_in_object.translation - reference.turned.palm.translation
            grasp_offset = max(grasp_offset, float(np.hypot(offset[0], offset[1])))
        frame = k % 10 == 0
        palm_world = world_from_base * palm_base
        observation = Observation(
            time=now,
            frames_seen=(visible,) if frame else (),
            palm_to_object=measures.distance,
            axis_angle=measures.axis_angle,
            axis_offset=measures.axis_offset,
            height_error=measures.height_error,
            finger_forces=(10.0, 10.0, 10.0) if gripped or phase > Phase.GRASPING else (0.0, 0.0, 0.0),
            grip_force=10.0,
            palm_to_carry=float(np.linalg.norm(palm_base.translation - motion.carry_position)),
            palm_height=float(palm_world.translation[2]),
            depth_error=0.0,
        )
        seen_object = seen_object or (frame and visible)
        machine.step(observation)
        if machine.phase == Phase.GRASPING and at_grasp is None:
            at_grasp = float(world_from_object.translation[0] - (world_from_base * robot.base_to_arm).translation[0])
        if frame:
            samples.append(
                {
                    "time": now,
                    "phase": machine.phase.name,
                    "q": robot.arm_positions(q).tolist(),
                    "palm": (world_from_base * palm_base).translation.tolist(),
                    "visible": visible,
                    "measures": measures,
                    "clik_error": float(np.linalg.norm(flange.translation - target.flange.translation)),
                }
            )
        if machine.phase in ENDED_PHASES:
            break
    history = [(t, p.name, r) for t, p, r in machine.history]
    return Rehearsal(history, machine.phase.name, errors, margin, seen_until, at_grasp, grasp_offset, samples)
