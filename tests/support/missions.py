"""Running `scripts/iauv mission` from tests and collecting what it wrote."""

from __future__ import annotations

import json
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from iauv_common.contract import PALM
from iauv_common.robot_model import RobotModel
from iauv_mission.report.series import load_series, rotation_matrix

from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
MissionRunner = Callable[[str, float], dict[str, Any]]


def run_mission(out: Path, speed: float, sensors: str) -> dict[str, Any]:
    completed = subprocess.run(
        [IAUV, "mission", "--speed", str(speed), "--sensors", sensors, "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    metrics = json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").is_file() else {}
    return {
        "returncode": completed.returncode,
        "stderr": completed.stderr,
        "metrics": metrics,
        "out": out,
        "speed": speed,
        "sensors": sensors,
    }


def run_configured_mission(
    tmp_path: Path, config: str, seed: int = 1, sensors: str = "noisy", speed: float = 0.25
) -> dict[str, Any]:
    """`scripts/iauv mission --config` with the YAML text `config`, at `speed` [m/s]; its metrics
    (asserted written), transitions and output folder."""
    path = tmp_path / "config.yaml"
    path.write_text(config)
    out = tmp_path / "mission"
    command = [IAUV, "mission", "--sensors", sensors, "--seed", str(seed), "--speed", str(speed)]
    command += ["--config", str(path), "--out", str(out)]
    result = subprocess.run([*command, "--quiet"], capture_output=True, text=True, timeout=900)
    assert (out / "metrics.json").is_file(), result.stderr[-3000:]
    return {
        "metrics": json.loads((out / "metrics.json").read_text()),
        "transitions": json.loads((out / "mission.json").read_text())["transitions"],
        "out": out,
        "stderr": result.stderr,
    }


def phase_start(transitions: list[dict[str, Any]], phase: str) -> float:
    return next(t["time"] for t in transitions if t["phase"] == phase)


def palm_offset_from_the_axis(out: Path, at: float) -> float:
    """Horizontal distance [m] of the true palm (on the hand's axis) from the object's true axis at sim
    time `at` [s], from the bag's ground truth and joint_states. The series' times count from the bag's
    first ground truth, which is not sim time 0 when the recorder missed the first ticks (it once did,
    by 0.52 s, and the offset was taken half a second late)."""
    series = load_series(out / "bag")
    robot = RobotModel(series.robot_description)
    since_start = at - series.start_ns * 1e-9
    k = int(np.searchsorted(series.joint_time, since_start - 1e-6))
    assert k < len(series.joint_time) and abs(series.joint_time[k] - since_start) < 0.006, f"no joint_states at {at} s"
    q = robot.configuration(dict(zip(series.joint_names, series.joint_positions[k], strict=True)))
    when = series.joint_time[k : k + 1]
    vehicle, obj = series.vehicle.at(when), series.object.at(when)
    palm = pin.SE3(rotation_matrix(vehicle.orientation[0]), vehicle.position[0]) * robot.placement_in_base(q, PALM)
    in_object = pin.SE3(rotation_matrix(obj.orientation[0]), obj.position[0]).actInv(palm.translation)
    return float(np.hypot(in_object[0], in_object[1]))
