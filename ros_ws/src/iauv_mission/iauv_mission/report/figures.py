"""The mission's figures, after the paper's Figures 27-31, plus the fingertip contact forces (PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from iauv_common.contract import FINGERS as FINGER_NAMES
from iauv_common.contract import PALM, fingertip_frame

from iauv_mission.report.metrics import AXES, pose_errors
from iauv_mission.report.series import MissionSeries, world_frames

MARKED_PHASES = ("TRACKING", "POSITIONING", "GRASPING", "LIFTING", "COMPLETED", "ABORTED")
FINGERS = ("finger 1 (thumb)", "finger 2", "finger 3")


def phase_lines(axes: plt.Axes, series: MissionSeries) -> None:
    for time, name, _ in series.phases:
        if name in MARKED_PHASES:
            axes.axvline(time, color="0.6", linewidth=0.8, linestyle="--")


def label_phases(axes: plt.Axes, series: MissionSeries) -> None:
    top = axes.get_ylim()[1]
    for time, name, _ in series.phases:
        if name in MARKED_PHASES:
            axes.text(time, top, f" {name.lower()}", rotation=90, va="top", ha="left", fontsize=7, color="0.4")


def trajectories(series: MissionSeries, path: Path) -> None:
    """Figure 27: 3-D trajectories of the vehicle, the gripper (palm), the fingertips and the object."""
    tips = [fingertip_frame(f) for f in FINGER_NAMES]
    placements = world_frames(series, [PALM, *tips])
    frames = {name: np.array([p.translation for p in values]).reshape(-1, 3) for name, values in placements.items()}
    figure = plt.figure(figsize=(8, 6))
    axes = figure.add_subplot(projection="3d")
    axes.plot(*series.vehicle.position.T, label="vehicle (CG)", linewidth=1.5)
    axes.plot(*frames[PALM].T, label="gripper (palm)", linewidth=1.2)
    for k, tip in enumerate(tips):
        axes.plot(*frames[tip].T, linewidth=0.6, label=f"fingertip {k + 1}")
    axes.plot(*series.object.position.T, label="object (CM)", linewidth=2.0, color="k")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_zlabel("z [m]")
    axes.set_title("Three-dimensional trajectories (cf. paper Figure 27)")
    axes.legend(loc="upper left", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def vehicle_errors(series: MissionSeries, path: Path) -> None:
    """Figure 28: the vehicle's pose error, six axes."""
    time, errors = pose_errors(series)
    figure, grid = plt.subplots(3, 2, figsize=(10, 7), sharex=True)
    for k, axis in enumerate(AXES):
        axes = grid[k % 3, k // 3]
        scale, unit = (100.0, "cm") if k < 3 else (np.degrees(1.0), "deg")
        axes.plot(time, errors[:, k] * scale, linewidth=1.0)
        phase_lines(axes, series)
        axes.set_ylabel(f"{axis} error [{unit}]")
        axes.grid(True, alpha=0.3)
    for axes in grid[-1]:
        axes.set_xlabel("time [s]")
    figure.suptitle("AUV pose error, reference minus ground truth (cf. paper Figure 28)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def arm_error(series: MissionSeries, path: Path) -> None:
    """Figure 29: the arm's position error (flange reference minus encoders) in the shoulder frame."""
    error = (series.flange_reference - series.flange_measured) * 100.0
    figure, axes = plt.subplots(figsize=(9, 4.5))
    for k, axis in enumerate("xyz"):
        axes.plot(series.arm_time, error[:, k], label=axis, linewidth=1.0)
    phase_lines(axes, series)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("position error [cm]")
    axes.grid(True, alpha=0.3)
    axes.legend()
    label_phases(axes, series)
    axes.set_title("Arm position error, shoulder (arm_base) frame (cf. paper Figure 29)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def thumb_error(series: MissionSeries, path: Path) -> None:
    """Figure 30: the thumb's fingertip position error in its finger frame."""
    figure, axes = plt.subplots(figsize=(9, 4))
    if len(series.gripper_time):
        error = (series.tip_reference[:, 0, :2] - series.tip_position[:, 0, :2]) * 1000.0
        axes.plot(series.gripper_time, error[:, 0], label="x (along the hand)", linewidth=1.0)
        axes.plot(series.gripper_time, error[:, 1], label="y (radial)", linewidth=1.0)
    phase_lines(axes, series)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("fingertip position error [mm]")
    axes.grid(True, alpha=0.3)
    axes.legend()
    axes.set_title("Thumb position error, reference minus encoders (cf. paper Figure 30)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def object_position(series: MissionSeries, path: Path) -> None:
    """Figure 31: the object's centre of mass, x, y, z."""
    figure, grid = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for k, axis in enumerate("xyz"):
        grid[k].plot(series.object.time, series.object.position[:, k], linewidth=1.2)
        phase_lines(grid[k], series)
        grid[k].set_ylabel(f"{axis} [m]")
        grid[k].grid(True, alpha=0.3)
    grid[-1].set_xlabel("time [s]")
    figure.suptitle("Object position (cf. paper Figure 31)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def contact_forces(series: MissionSeries, path: Path) -> None:
    """Normal contact force of each fingertip on the object, with the force limit and setpoint."""
    figure, axes = plt.subplots(figsize=(9, 4))
    for k in range(3):
        axes.plot(series.finger_force_time, series.finger_force[:, k], label=FINGERS[k], linewidth=1.0)
    axes.axhline(series.force_limit, color="r", linestyle=":", label="force limit")
    axes.axhline(series.force_setpoint, color="0.3", linestyle="--", linewidth=0.8, label="setpoint")
    phase_lines(axes, series)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("normal force [N]")
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize=8)
    axes.set_title("Fingertip contact forces on the object (ground truth)")
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


FIGURES = {
    "fig27_trajectories.png": trajectories,
    "fig28_vehicle_pose_error.png": vehicle_errors,
    "fig29_arm_position_error.png": arm_error,
    "fig30_thumb_position_error.png": thumb_error,
    "fig31_object_position.png": object_position,
    "contact_forces.png": contact_forces,
}


def draw_all(series: MissionSeries, directory: Path) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, draw in FIGURES.items():
        draw(series, directory / name)
        written.append(directory / name)
    return written
