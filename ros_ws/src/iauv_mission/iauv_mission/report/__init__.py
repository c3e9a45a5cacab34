"""The mission report: metrics.json and the figures of a mission, from its bag (`scripts/iauv report DIR`).

DIR is a mission's output directory (bag/, and from `scripts/iauv mission` mission.json with the
outcome and the timing figures, and params/ with every node's parameters) or a bag folder itself; the
figures go into DIR/figures. The run's own parameters are read first, the packages' defaults after.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from iauv_common.atomic_files import write_json_atomically
from iauv_common.contract import ENDED_PHASES
from iauv_common.parameter_files import load_parameter_file, package_defaults

from iauv_mission.report.figures import draw_all
from iauv_mission.report.metrics import MissionContext, compute_metrics
from iauv_mission.report.series import load_series


def control_parameters(directory: Path) -> dict[str, Any]:
    """The controllers' parameters of the run (DIR/params/control.yaml), else their defaults."""
    run = directory / "params" / "control.yaml"
    return load_parameter_file(run) if run.is_file() else package_defaults("iauv_control", "control")


def mission_context(directory: Path, series_reference_speed: float) -> MissionContext:
    """The cruise speed and acceleration time the run was given, and its outcome (mission.json)."""
    reference = control_parameters(directory).get("reference", {})
    speed = float(reference.get("cruise_speed", series_reference_speed))
    outcome_file = directory / "mission.json"
    outcome = json.loads(outcome_file.read_text()) if outcome_file.is_file() else {}
    return MissionContext(
        cruise_speed=float(outcome.get("speed", speed)),
        acceleration_time=float(reference["acceleration_time"]),
        outcome=outcome,
    )


def bag_of(directory: Path) -> Path:
    for candidate in (directory / "bag", directory):
        if (candidate / "metadata.yaml").is_file():
            return candidate
    raise FileNotFoundError(f"{directory}: no bag (neither {directory / 'bag'} nor {directory} holds metadata.yaml)")


def analysis_end_ns(outcome: dict[str, Any]) -> int | None:
    """The sim time [ns] up to which a run is analysed: its final phase plus the post_completion_time it
    ran with. The mission stops its processes on the wall clock, so the bag itself ends a little later
    or sooner from run to run; cut there, two runs with the same seed give the same metrics."""
    post = outcome.get("post_completion_time")
    ended = [t for t in outcome.get("transitions") or [] if t["phase"] in {p.name for p in ENDED_PHASES}]
    if post is None or not ended:
        return None
    return round((ended[-1]["time"] + post) * 1e9)


def write_report(directory: Path) -> dict[str, Any]:
    outcome_file = directory / "mission.json"
    outcome = json.loads(outcome_file.read_text()) if outcome_file.is_file() else {}
    series = load_series(bag_of(directory), analysis_end_ns(outcome))
    reference_speed = float(series.reference.linear[:, 0].max()) if len(series.reference.time) else 0.0
    metrics = compute_metrics(series, mission_context(directory, reference_speed))
    metrics["figures"] = [str(p.relative_to(directory)) for p in draw_all(series, directory / "figures")]
    write_json_atomically(directory / "metrics.json", metrics)
    return metrics
