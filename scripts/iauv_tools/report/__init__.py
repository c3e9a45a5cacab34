"""`scripts/iauv report DIR`: metrics.json and the figures of a mission, from its bag.

DIR is a mission's output directory (it holds bag/ and, from `scripts/iauv mission`, mission.json with
the cruise speed) or a bag folder itself; the figures go into DIR/figures.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from iauv_control.ros_support import load_defaults
from iauv_tools.report.figures import draw_all
from iauv_tools.report.metrics import MissionContext, compute_metrics
from iauv_tools.report.series import load_series


def mission_context(directory: Path, series_reference_speed: float) -> MissionContext:
    """The cruise speed from mission.json, else the reference's top speed; the acceleration time from
    the vehicle controller's parameters of the run, else its defaults."""
    speed = series_reference_speed
    outcome = directory / "mission.json"
    if outcome.is_file():
        speed = float(json.loads(outcome.read_text())["speed"])
    acceleration = float(load_defaults("iauv_control", "control")["reference"]["acceleration_time"])
    return MissionContext(cruise_speed=speed, acceleration_time=acceleration)


def bag_of(directory: Path) -> Path:
    for candidate in (directory / "bag", directory):
        if (candidate / "metadata.yaml").is_file():
            return candidate
    raise FileNotFoundError(f"{directory}: no bag (neither {directory / 'bag'} nor {directory} holds metadata.yaml)")


def write_report(directory: Path) -> dict[str, Any]:
    series = load_series(bag_of(directory))
    reference_speed = float(series.reference.linear[:, 0].max()) if len(series.reference.time) else 0.0
    metrics = compute_metrics(series, mission_context(directory, reference_speed))
    metrics["figures"] = [str(p.relative_to(directory)) for p in draw_all(series, directory / "figures")]
    (directory / "metrics.json").write_text(json.dumps(metrics, indent=2))
    return metrics
