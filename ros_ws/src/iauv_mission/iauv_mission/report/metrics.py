"""The figures of merit of a mission, from its recorded ground truth and the controllers' states.

What the paper reports (section "Results") and what its acceptance needs: the grasp judged in the world
(the object lifted above where it lay on the floor, and held: it moves with the hand at the end, from
ground_truth/object, the true vehicle pose and joint_states; contact forces are reported when the
simulator publishes ground_truth/contacts), the vehicle's speed
and pose errors along its reference (Figure 28), the arm's and the thumb's position errors (Figures
29, 30), the object's path (Figure 31) and the contact forces against the gripper's force limit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin
from iauv_common.robot_model import RobotModel

from iauv_mission.report.series import MissionSeries, Trajectory, rotation_matrix, world_frames

AXES = ["x", "y", "z", "roll", "pitch", "yaw"]
HELD_WINDOW = 2.0  # [s] at the end over which a held object stays put in the hand
HELD_DRIFT = 0.01  # [m] it may move this much relative to the palm meanwhile
OFF_THE_FLOOR = 0.01  # [m] and be at least this far above where it lay
RECORDING_START = 0.05  # [s] a bag whose first tick, or its ground truth, begins later (or ends sooner) lost it


@dataclass(frozen=True)
class MissionContext:
    cruise_speed: float  # [m/s]
    acceleration_time: float  # [s]
    outcome: dict[str, Any] = field(default_factory=dict)  # mission.json, when there is one


def held_in_hand(series: MissionSeries) -> tuple[bool, float]:
    """Whether the object moves with the hand over the last HELD_WINDOW seconds: its position in the
    palm frame (true vehicle pose, joint_states) stays within HELD_DRIFT, and it is off the floor.
    Returns that and the drift [m]."""
    if not len(series.object.time) or not len(series.joint_time):
        return False, float("nan")
    times = series.joint_time[series.joint_time >= series.joint_time[-1] - HELD_WINDOW]
    palms = world_frames(series, ["palm"], times)["palm"]
    objects = series.object.at(times).position
    in_palm = np.array([p.actInv(o) for p, o in zip(palms, objects, strict=True)])
    drift = float(np.max(np.linalg.norm(in_palm - in_palm[-1], axis=1)))
    lifted = float(series.object.position[-1, 2] - series.object.position[0, 2])
    return drift <= HELD_DRIFT and lifted >= OFF_THE_FLOOR, drift


def wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def covered(reference: Trajectory, truth: Trajectory) -> np.ndarray:
    """Which reference stamps the ground truth reaches (at or before its last sample): a bag that lost
    the simulator's last ticks must not set the last pose it has against later references (one run at
    0.2 m/s lost 0.42 s that way and showed an 8.4 cm x-error it never had)."""
    return reference.time <= (truth.time[-1] if len(truth.time) else -np.inf) + 1e-9


def pose_errors(series: MissionSeries) -> tuple[np.ndarray, np.ndarray]:
    """Reference minus ground truth of the vehicle (Figure 28): reference_minus_truth of the series."""
    return reference_minus_truth(series.reference, series.vehicle)


def reference_minus_truth(reference: Trajectory, truth: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """x, y, z [m] in world, roll, pitch, yaw [rad] of `reference` minus `truth` (times [s]), at the
    reference's stamps that the ground truth reaches."""
    reference = reference.select(covered(reference, truth))
    if not len(reference.time):
        return np.zeros(0), np.zeros((0, 6))
    truth = truth.at(reference.time)
    position = reference.position - truth.position
    angles = wrap(reference.euler() - truth.euler())
    return reference.time, np.hstack([position, angles])


def stats(values: np.ndarray) -> dict[str, float]:
    values = np.asarray(values, dtype=float)
    if not values.size:
        return {"max_abs": float("nan"), "rms": float("nan")}
    return {"max_abs": float(np.max(np.abs(values))), "rms": float(np.sqrt(np.mean(values**2)))}


def phase_windows(series: MissionSeries, end: float) -> list[tuple[str, float, float]]:
    windows = []
    for k, (start, name, _) in enumerate(series.phases):
        stop = series.phases[k + 1][0] if k + 1 < len(series.phases) else end
        windows.append((name, start, stop))
    return windows


def phase_start(series: MissionSeries, name: str) -> float | None:
    return next((t for t, n, _ in series.phases if n == name), None)


def errors_in_camera(
    cameras: list[pin.SE3], objects: list[pin.SE3], positions: np.ndarray, orientations: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each pose estimate against the truth: its position error [m] and rotation error [rad].

    Args: cameras and objects: the true camera_optical and object placements in world at each
    estimate; positions (N x 3) [m] and orientations (N x 4, quaternions x y z w): the estimated object
    in camera_optical."""
    position, angle = np.zeros(len(cameras)), np.zeros(len(cameras))
    for k, (camera, obj) in enumerate(zip(cameras, objects, strict=True)):
        truth = camera.actInv(obj)
        position[k] = np.linalg.norm(truth.translation - positions[k])
        angle[k] = np.linalg.norm(pin.log3(rotation_matrix(orientations[k]) @ truth.rotation.T))
    return position, angle


def estimate_errors(series: MissionSeries) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and rotation [rad] error of each pose estimate (the object in camera_optical from
    POSIT) against the truth (true vehicle pose and encoders for the camera, the simulator's object
    pose)."""
    if not len(series.estimate_time) or not len(series.joint_time):
        return np.zeros(0), np.zeros(0)
    robot = RobotModel(series.robot_description)
    vehicle, obj = series.vehicle.at(series.estimate_time), series.object.at(series.estimate_time)
    index = np.clip(np.searchsorted(series.joint_time, series.estimate_time + 1e-9) - 1, 0, len(series.joint_time) - 1)
    cameras, objects = [], []
    for k in range(len(series.estimate_time)):
        q = robot.configuration(dict(zip(series.joint_names, series.joint_positions[index[k]], strict=True)))
        cameras.append(
            pin.SE3(rotation_matrix(vehicle.orientation[k]), vehicle.position[k])
            * robot.placement_in_base(q, "camera_optical")
        )
        objects.append(pin.SE3(rotation_matrix(obj.orientation[k]), obj.position[k]))
    return errors_in_camera(cameras, objects, series.estimate_camera_position, series.estimate_camera_orientation)


def end_warnings(reference: Trajectory, truth: Trajectory) -> list[str]:
    """A bag whose ground truth ends before the stack's references: the recording lost the end."""
    if not len(truth.time) or not len(reference.time) or reference.time[-1] - truth.time[-1] <= RECORDING_START:
        return []
    return [
        f"ground truth ends {reference.time[-1] - truth.time[-1]:.2f} s before the stack's last reference: "
        "the bag lost the end of the mission; the figures stop there"
    ]


def start_warnings(first_tick_ns: int, ground_truth_start_ns: int) -> list[str]:
    """What a bag lost of the mission's start: tick 0 is at t = 0, also after a restart
    (docs/interfaces.md, "Ticks and stamps", "Restarts"), and ground truth comes with every tick.
    first_tick_ns: the bag's first joint_states [ns of sim time]; ground_truth_start_ns: its first
    ground_truth/odom [ns]."""
    lines = []
    if first_tick_ns * 1e-9 > RECORDING_START:
        lines.append(
            f"the bag's first tick (joint_states) is at {first_tick_ns * 1e-9:.2f} s, not 0: "
            "the recording lost the start of the mission"
        )
    gap = (ground_truth_start_ns - first_tick_ns) * 1e-9
    if gap > RECORDING_START:
        lines.append(
            f"ground truth starts at {gap:.2f} s: the bag lost the start of the mission; the figures begin there"
        )
    return lines


def compute_metrics(series: MissionSeries, context: MissionContext) -> dict[str, Any]:
    end = float(series.vehicle.time[-1])
    start = phase_start(series, "NAVIGATION") or 0.0
    bag_phase = series.phases[-1][1] if series.phases else "unknown"
    outcome = context.outcome
    metrics: dict[str, Any] = {
        "duration": end,
        "phases": [{"time": t, "phase": n, "reason": r} for t, n, r in series.phases],
        # The mission's verdict when it gave one (it outlives the bag: a crash leaves no last tick).
        "final_phase": outcome.get("phase", bag_phase),
        "final_reason": outcome.get("reason", series.phases[-1][2] if series.phases else ""),
        "bag_final_phase": bag_phase,
        "counts": series.counts,
        "warnings": start_warnings(series.first_tick_ns, series.start_ns)
        + end_warnings(series.reference, series.vehicle),
    }
    if "timing" in outcome:
        metrics["timing"] = outcome["timing"]
    # The grasp: in the world, the object's height above where it lay, and whether the hand holds it.
    forces = series.finger_force
    held, drift = held_in_hand(series)
    rest_z = float(series.object.position[0, 2]) if len(series.object.time) else float("nan")
    heights = series.object.position[:, 2] - rest_z
    metrics["grasp"] = {
        "held_at_end": held,
        "drift_in_hand": drift,
        "lift_at_end": float(heights[-1]) if heights.size else float("nan"),
        "max_lift": float(np.max(heights)) if heights.size else float("nan"),
        "finger_force_max": [float(v) for v in np.max(forces, axis=0)] if len(forces) else [],
        "finger_force_at_end": [float(v) for v in forces[-1]] if len(forces) else [],
        "force_limit": series.force_limit,
        "force_setpoint": series.force_setpoint,
        "within_force_limit": bool(not len(forces) or np.max(forces) <= series.force_limit),
        "object_start": series.object.position[0].tolist() if len(series.object.time) else [],
        "object_end": series.object.position[-1].tolist() if len(series.object.time) else [],
    }
    # The vehicle: speed after the acceleration, pose errors along the reference.
    # From the end of the acceleration until an abort (a safe abort stops the vehicle on purpose).
    cruise_from = start + context.acceleration_time
    cruise_until = phase_start(series, "ABORTED") or float("inf")
    surge = series.vehicle.linear[:, 0]
    after = (series.vehicle.time >= cruise_from) & (series.vehicle.time < cruise_until)
    time, errors = pose_errors(series)
    metrics["vehicle"] = {
        "cruise_speed": context.cruise_speed,
        "min_speed_after_acceleration": float(np.min(surge[after])) if np.any(after) else float("nan"),
        "min_speed_ratio": float(np.min(surge[after]) / context.cruise_speed) if np.any(after) else float("nan"),
        "pose_error": {axis: stats(errors[:, k]) for k, axis in enumerate(AXES)},
        "navigation_position_error": stats(
            np.linalg.norm(series.navigation.position - series.vehicle.at(series.navigation.time).position, axis=1)
        )
        if len(series.navigation.time)
        else stats(np.zeros(0)),
    }
    # The arm and the thumb, per phase (Figures 29, 30).
    arm_error = series.flange_reference - series.flange_measured
    thumb_error = (
        series.tip_reference[:, 0, :2] - series.tip_position[:, 0, :2] if len(series.gripper_time) else np.zeros((0, 2))
    )
    per_phase = {}
    for name, t0, t1 in phase_windows(series, end):
        arm_sel = (series.arm_time >= t0) & (series.arm_time < t1)
        thumb_sel = (series.gripper_time >= t0) & (series.gripper_time < t1)
        per_phase[name] = {
            "arm_position_error": stats(np.linalg.norm(arm_error[arm_sel], axis=1)),
            "thumb_position_error": stats(np.linalg.norm(thumb_error[thumb_sel], axis=1)),
        }
    metrics["arm"] = {"per_phase": per_phase, "overall": stats(np.linalg.norm(arm_error, axis=1))}
    # Perception.
    position, angle = estimate_errors(series)

    def figure(errors: np.ndarray, reduce: Any) -> float:
        return float(reduce(errors)) if errors.size else float("nan")

    metrics["perception"] = {
        "frames": int(len(series.pose_time)),
        "frames_with_pose": int(np.sum(series.pose_valid)),
        "position_error_median": figure(position, np.median),
        "position_error_p95": figure(position, lambda e: np.percentile(e, 95)),
        "position_error_max": figure(position, np.max),
        "angle_error_median": figure(angle, np.median),  # [rad]
        "angle_error_p95": figure(angle, lambda e: np.percentile(e, 95)),
    }
    metrics["summary"] = summary(metrics)
    return metrics


def summary(m: dict[str, Any]) -> list[str]:
    g, v, arm, perception = m["grasp"], m["vehicle"], m["arm"]["overall"], m["perception"]
    held = "held" if g["held_at_end"] else "NOT held"
    max_force = max(g["finger_force_max"], default=float("nan"))
    pitch = np.degrees(v["pose_error"]["pitch"]["max_abs"])
    lines = [f"WARNING: {w}" for w in m["warnings"]] + [
        f"final phase {m['final_phase']} after {m['duration']:.1f} s; object {held} at the end, "
        f"lifted {100 * g['lift_at_end']:.1f} cm (max {100 * g['max_lift']:.1f} cm)",
        f"fingertip forces max {max_force:.1f} N (limit {g['force_limit']:.0f} N)",
        forward_speed_text(v) + "; max x-error "
        f"{100 * v['pose_error']['x']['max_abs']:.2f} cm, max pitch error {pitch:.2f} deg",
        f"arm position error rms {100 * arm['rms']:.2f} cm (max {100 * arm['max_abs']:.2f} cm); "
        f"pose estimates {perception['frames_with_pose']}/{perception['frames']} frames, error median "
        f"{1000 * perception['position_error_median']:.1f} mm, p95 {1000 * perception['position_error_p95']:.1f} mm, "
        f"{np.degrees(perception['angle_error_median']):.2f} deg",
    ]
    if "timing" in m:
        lines.append(timing_line(m["timing"]))
    return lines


def forward_speed_text(v: dict[str, Any]) -> str:
    if np.isnan(v["min_speed_after_acceleration"]):
        return f"forward speed: the mission ended before the acceleration to {v['cruise_speed']:.2f} m/s did"
    return (
        f"forward speed after the acceleration >= {v['min_speed_after_acceleration']:.3f} m/s "
        f"({100 * v['min_speed_ratio']:.0f}% of {v['cruise_speed']:.2f})"
    )


def timing_line(t: dict[str, Any]) -> str:
    """The simulator's timing figures as one line (mission.json's "timing")."""
    latency, age = t["command_latency_ms"], t["command_age_ms"]
    refused = sum(t["refused"].values()) + sum(t["rejected"].values())
    return (
        f"ticks {t['ticks']}: {t['unanswered_ticks']} unanswered, {t['ticks_answered_in_time']} answered before "
        f"the step and within a period, {t.get('ticks_answered_within_a_period', 'n/a')} within a period of "
        f"their joint_states, {refused} commands refused or rejected; command latency p50 {latency['p50']:.1f} ms, p99 "
        f"{latency['p99']:.1f} ms, max {latency['max']:.1f} ms; command age p99 {age['p99']:.0f} ms"
    ) + (f"; sim/wall {t['real_time_factor_over_run']:.2f} over the run" if "real_time_factor_over_run" in t else "")
