"""`scripts/iauv mission` end to end: the real processes, the paper's three speeds (Table 8).

Each mission runs once per session (tests/e2e/conftest.py) and the tests read its metrics.json, written
by the report from the recorded ground truth.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.support.missions import MissionRunner

pytestmark = [pytest.mark.process, pytest.mark.e2e]


@pytest.fixture(
    scope="session",
    params=[("ideal", 0.1), ("ideal", 0.2), ("ideal", 0.25), ("noisy", 0.1), ("noisy", 0.25)],
    ids=lambda p: f"{p[0]}-{p[1]}",
)
def mission(request: pytest.FixtureRequest, missions: MissionRunner) -> dict[str, Any]:
    return missions(*request.param)


def test_the_cylinder_is_grasped_lifted_and_held(mission: dict[str, Any]) -> None:
    m = mission["metrics"]
    assert mission["returncode"] == 0, mission["stderr"][-3000:]
    assert m["final_phase"] == "COMPLETED"
    assert m["grasp"]["held_at_end"]
    assert m["grasp"]["lift_at_end"] >= 0.05


def test_the_vehicle_never_slows_below_ninety_percent_of_cruise(mission: dict[str, Any]) -> None:
    assert mission["metrics"]["vehicle"]["min_speed_ratio"] >= 0.9


def test_fingertip_forces_stay_within_the_limit(mission: dict[str, Any]) -> None:
    grasp = mission["metrics"]["grasp"]
    assert grasp["within_force_limit"] and max(grasp["finger_force_max"]) <= grasp["force_limit"]


def test_the_x_error_at_full_speed_is_at_most_two_centimetres(mission: dict[str, Any]) -> None:
    if mission["sensors"] != "ideal" or mission["speed"] != 0.25:
        pytest.skip("the paper's 2 cm (Figure 28) is for 0.25 m/s with ideal sensors")
    assert mission["metrics"]["vehicle"]["pose_error"]["x"]["max_abs"] <= 0.02


def test_the_mission_directory_holds_the_bag_logs_and_figures(mission: dict[str, Any]) -> None:
    out: Path = mission["out"]
    assert (out / "bag" / "metadata.yaml").is_file() and list((out / "bag").glob("*.mcap"))
    assert {p.name for p in (out / "logs").iterdir()} == {"simulator.log", "stack.log", "recorder.log"}
    parameters = {"simulator", "object", "navigation", "perception", "control", "sequencer", "stack_node"}
    assert {p.stem for p in (out / "params").iterdir()} == parameters
    for figure in mission["metrics"]["figures"]:
        assert (out / figure).stat().st_size > 10_000
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["phase"] == mission["metrics"]["final_phase"] == "COMPLETED"


def test_every_tick_is_answered_and_no_command_is_refused(mission: dict[str, Any]) -> None:
    """Lockstep: the stack answers every tick of the simulator (issue 17's dropped tick at 23.39 s is gone)."""
    timing = json.loads((mission["out"] / "mission.json").read_text())["timing"]
    assert timing["ticks"] >= 2000 and timing["unanswered_ticks"] == 0
    assert timing["refused"] == {} and timing["rejected"] == {} and timing["safe_state"] == []
    assert mission["metrics"]["timing"] == timing
    assert not mission["metrics"]["warnings"]
