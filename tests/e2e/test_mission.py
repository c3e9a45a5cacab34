"""`scripts/iauv mission` end to end: the real processes, the paper's three speeds (Table 8).

Each mission runs once per session (tests/e2e/conftest.py) and the tests read its metrics.json, written
by the report from the recorded ground truth.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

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
    # every phase from the first: the orchestrator's monitor is a participant of the start-up handshake
    phases = [t["phase"] for t in outcome["transitions"]]
    assert phases == ["NAVIGATION", "TRACKING", "POSITIONING", "GRASPING", "LIFTING", "COMPLETED"], phases
    assert outcome["transitions"][0]["time"] == 0.0


def test_every_tick_is_answered_and_no_command_is_refused(mission: dict[str, Any]) -> None:
    """Lockstep: the stack answers every tick of the simulator (issue 17's dropped tick at 23.39 s is gone)."""
    timing = json.loads((mission["out"] / "mission.json").read_text())["timing"]
    assert timing["ticks"] >= 2000 and timing["unanswered_ticks"] == 0
    outcome = json.loads((mission["out"] / "mission.json").read_text())
    # the diagnostics at the end: every tick (tick k's sim time is k * 10 ms, counted in whole ticks)
    assert abs(timing["ticks"] - round(outcome["sim_time"] / 0.01)) <= 1
    assert timing["refused"] == {} and timing["rejected"] == {} and timing["safe_state"] == []
    assert timing["real_time_factor_over_run"] > 0  # finite: the run's sim time over its wall time
    assert mission["metrics"]["timing"] == timing
    assert not mission["metrics"]["warnings"]


def test_the_bag_holds_every_tick_the_simulator_counted(mission: dict[str, Any]) -> None:
    """The stack stops while the simulator flushes its last messages, and the recorder after both
    (iauv_tools.launch.mission): the recorder misses none of the ticks the final diagnostics count."""
    ticks = json.loads((mission["out"] / "mission.json").read_text())["timing"]["ticks"]
    info = yaml.safe_load((mission["out"] / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    # one message a tick, and one more where the stop came between a tick's messages and its count
    for topic in ("/clock", "/iauv/joint_states", "/iauv/ground_truth/odom"):
        assert ticks <= counts[topic] <= ticks + 1, (topic, counts[topic], ticks)


def test_the_bag_holds_tf_and_tf_static_that_any_reader_reads(mission: dict[str, Any]) -> None:
    """Issue 16: the robot's frames are in the bag, under the standard tf2_msgs type, for every tool."""
    from iauv_common.message_definitions import stack_typestore
    from rosbags.highlevel import AnyReader

    with AnyReader([mission["out"] / "bag"], default_typestore=stack_typestore()) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types["/tf"] == types["/tf_static"] == "tf2_msgs/msg/TFMessage"
        static = [c for c in reader.connections if c.topic == "/tf_static"]
        (first,) = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=static)]
        assert {t.child_frame_id for t in first.transforms} >= {"world_ned", "camera_optical", "imu_link"}
        tf = [c for c in reader.connections if c.topic == "/tf"]
        parents = {}
        for count, (c, _, raw) in enumerate(reader.messages(connections=tf)):
            for t in reader.deserialize(raw, c.msgtype).transforms:
                parents[t.child_frame_id] = t.header.frame_id
            if count > 50:
                break
        assert parents["ground_truth/base_link"] == "world" and parents["odom"] == "world"
        assert parents["base_link"] == "odom" and parents["object"] == "world"
