"""One campaign run (iauv_tools.campaign.run): its row from what the mission wrote, an error or a
timeout as such, a finished run found again for --resume, and a run under way stopped when the campaign
is interrupted."""

from __future__ import annotations

import asyncio
import json
import threading
import time
from pathlib import Path

import pytest

from iauv_tools.campaign import run as run_module
from iauv_tools.campaign.run import (
    RunCancelledError,
    finished_result,
    mission_digest,
    result_row,
    run_directory,
    run_mission,
    stop_runs_under_way,
)
from tests.e2e.test_mission_lifecycle import processes_naming

RUN = {
    "run_id": "abc",
    "index": 3,
    "variables": {"seed": 2, "speed": 0.25, "current": [0.1, 0.0, 0.0]},
    "arguments": ["--seed", "2", "--speed", "0.25"],
    "config": {"parameters": {"control": {"arm": {"joint_bandwidth": 2.0}}}},
}


def mission_folder(root: Path, phase: str, transitions: list[str]) -> Path:
    folder = run_directory(root, RUN)
    (folder / "mission").mkdir(parents=True)
    timing = {"unanswered_ticks": 0, "command_latency_ms": {"p99": 12.5}, "real_time_factor": 0.03}
    timing["real_time_factor_over_run"] = 0.5  # the simulator's is its last diagnostics window
    outcome = {"phase": phase, "reason": "why", "sim_time": 20.0, "timing": timing}
    outcome["transitions"] = [{"time": float(i), "phase": p, "reason": ""} for i, p in enumerate(transitions)]
    (folder / "mission" / "mission.json").write_text(json.dumps(outcome))
    metrics = {
        "final_phase": phase,
        "grasp": {"lift_at_end": 0.15, "held_at_end": True, "finger_force_max": [14.0, 15.5, 13.0]},
        "vehicle": {"pose_error": {"x": {"max_abs": 0.004}}},
        "arm": {"overall": {"rms": 0.05}},
        "perception": {"position_error_median": 0.006, "position_error_p95": 0.03, "angle_error_median": 0.02},
    }
    (folder / "mission" / "metrics.json").write_text(json.dumps(metrics))
    return folder


def test_a_runs_row_carries_its_variables_outcome_and_figures(tmp_path: Path) -> None:
    folder = mission_folder(tmp_path, "ABORTED", ["NAVIGATION", "TRACKING", "GRASPING", "ABORTED"])
    row = result_row(RUN, folder, 1, False, 42.0)
    assert row["var_seed"] == 2 and row["var_current"] == "[0.1, 0.0, 0.0]"
    assert (row["status"], row["outcome"], row["completed"], row["aborted_in"]) == ("ok", "ABORTED", False, "GRASPING")
    assert (row["lift_at_end"], row["max_x_error"], row["max_finger_force"]) == (0.15, 0.004, 15.5)
    assert (row["pose_error_median"], row["pose_error_p95"], row["pose_angle_error_median"]) == (0.006, 0.03, 0.02)
    assert (row["command_latency_p99_ms"], row["wall_time"], row["folder"]) == (12.5, 42.0, "runs/0003-abc")
    assert row["real_time_factor"] == 0.5
    assert row["mission_digest"] == mission_digest(RUN)


def test_the_mission_digest_tells_runs_of_the_same_variables_and_other_settings_apart() -> None:
    """Twin campaigns (reliability.yaml, reliability_balanced_2hz.yaml) share run ids, not digests."""
    same = json.loads(json.dumps(RUN))
    other = RUN | {"config": {"parameters": {"control": {"arm": {"joint_bandwidth": 1.5}}}}}
    assert mission_digest(same) == mission_digest(RUN) != mission_digest(other)
    assert mission_digest(RUN) != mission_digest(RUN | {"arguments": ["--seed", "2", "--speed", "0.2"]})


def test_a_run_without_a_result_file_is_an_error_and_a_timeout_says_so(tmp_path: Path) -> None:
    folder = run_directory(tmp_path, RUN)
    folder.mkdir(parents=True)
    (folder / "mission.log").write_text("Traceback ...\nRuntimeError: boom\n")
    row = result_row(RUN, folder, 1, False, 3.0)
    assert (row["status"], row["outcome"], row["completed"]) == ("error", "ERROR", False)
    assert "RuntimeError: boom" in row["reason"]
    assert result_row(RUN, folder, -9, True, 900.0)["status"] == "timeout"


def test_a_finished_run_is_found_for_resume(tmp_path: Path) -> None:
    assert finished_result(tmp_path, RUN) is None
    folder = run_directory(tmp_path, RUN)
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps({"run_id": "abc", "completed": True}))
    assert finished_result(tmp_path, RUN) == {"run_id": "abc", "completed": True}


def test_an_interrupted_campaign_stops_the_mission_under_way_and_its_nodes_and_the_run_gives_no_row(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A stand-in for `scripts/iauv mission`: it starts a node in a session of its own that names the
    run's folder and ignores SIGINT (as a node whose mission died before it could stop it), then waits."""
    mission = tmp_path / "iauv"
    mission.write_text(
        "#!/usr/bin/env python3\n"
        "import signal, subprocess, sys, time\n"
        "out = sys.argv[sys.argv.index('--out') + 1]\n"
        "node = 'import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); time.sleep(600)'\n"
        "subprocess.Popen([sys.executable, '-c', node, out], start_new_session=True)\n"
        "time.sleep(600)\n"
    )
    mission.chmod(0o755)
    monkeypatch.setattr(run_module, "IAUV", mission)
    run = RUN | {"arguments": [], "config": {}, "wall_timeout": 600.0}
    folder = run_directory(tmp_path, run)
    outcome: list[BaseException] = []

    def worker() -> None:
        try:
            run_mission(run, str(tmp_path), "failed")
        except RunCancelledError as error:
            outcome.append(error)

    thread = threading.Thread(target=worker)
    thread.start()
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and not processes_naming(str(folder / "mission"), "-c"):
        time.sleep(0.05)
    assert processes_naming(str(folder / "mission"), "-c"), "the stand-in's node did not start"
    assert asyncio.run(stop_runs_under_way(grace=5.0)) == 1
    thread.join(10.0)
    assert len(outcome) == 1  # RunCancelledError
    assert not (folder / "result.json").exists()  # no row: --resume runs it again
    assert not processes_naming(str(folder))  # the mission and its node are gone
    assert asyncio.run(stop_runs_under_way(grace=5.0)) == 0
