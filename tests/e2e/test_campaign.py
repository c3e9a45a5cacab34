"""`scripts/iauv campaign` end to end (issue 18): a campaign on a local Dask cluster, whose table agrees
with its runs' own metrics.json and whose two missions at once, each in a domain it leased, give the
figures of the same mission run alone, and which goes on from its published table when its folders
are gone; and a campaign through a real scheduler with two workers, one
of which is killed mid-run: its mission is retried on the other and the results are complete."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

from iauv_tools.campaign.results import read_table
from tests.e2e.test_mission_lifecycle import processes_naming
from tests.support.missions import IAUV, MissionRunner

pytestmark = [pytest.mark.process, pytest.mark.e2e]
SPEC = """
name: {name}
grid:
  speed: [0.25]
  sensors: [ideal]
  seed: {seeds}
"""


def campaign(tmp_path: Path, name: str, seeds: list[int], *options: str, **popen: Any) -> subprocess.Popen:
    spec = tmp_path / f"{name}.yaml"
    spec.write_text(SPEC.format(name=name, seeds=seeds))
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}  # each mission leases its own
    command = [IAUV, "campaign", str(spec), "--out", str(tmp_path / name), *options]
    return subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **popen)


def metrics_of(out: Path, row: dict[str, Any]) -> dict[str, Any]:
    return json.loads((out / row["folder"] / "mission" / "metrics.json").read_text())


def test_a_local_campaign_table_agrees_with_its_runs_and_parallel_missions_match_one_alone(
    tmp_path: Path, missions: MissionRunner
) -> None:
    process = campaign(tmp_path, "local", [1, 2], "--workers", "2")
    output, _ = process.communicate(timeout=1200)
    assert process.returncode == 0, output[-3000:]
    out = tmp_path / "local"
    rows = read_table(out)
    assert [r["var_seed"] for r in rows] == [1, 2]
    for row in rows:
        metrics = metrics_of(out, row)
        assert row["completed"] == (metrics["final_phase"] == "COMPLETED")
        assert row["success"] == (row["completed"] and metrics["grasp"]["held_at_end"])  # lifted 16 cm, at speed
        assert row["lift_at_end"] == metrics["grasp"]["lift_at_end"]
        assert row["max_x_error"] == metrics["vehicle"]["pose_error"]["x"]["max_abs"]
        assert row["max_finger_force"] == max(metrics["grasp"]["finger_force_max"])
        assert row["bag"] == ""  # succeeded: its bag is not kept (--keep-bags failed)
    report = (out / "report.html").read_text()
    assert (
        f"{len(rows)} runs, {sum(r['success'] for r in rows)} succeeded ({sum(r['completed'] for r in rows)} COMPLETED)"
        in report
    )
    assert report.count("data:image/png;base64,") >= 2
    alone = missions("ideal", 0.25)["metrics"]  # seed 1, run alone
    seed_one = metrics_of(out, rows[0])
    for key in ("phases", "grasp", "vehicle", "arm", "perception"):  # lockstep: the same, bit for bit
        assert seed_one[key] == alone[key], key
    domains = {json.loads((out / r["folder"] / "mission" / "mission.json").read_text())["domain_id"] for r in rows}
    assert len(domains) == 2
    published = tmp_path / "published"  # a report in a repository, its run folders gone: the campaign goes on
    subprocess.run([IAUV, "campaign-report", str(out), "--publish", str(published)], check=True, capture_output=True)
    again = campaign(tmp_path, "local-again", [1, 2], "--resume-from", str(published / "results.csv"))
    output, _ = again.communicate(timeout=600)
    assert again.returncode == 0, output[-3000:]
    assert "2 finished runs taken from" in output and "(2 already done)" in output
    assert not list((tmp_path / "local-again").glob("runs/*/mission.log"))  # no mission ran again
    taken = read_table(tmp_path / "local-again")
    assert [{k: v for k, v in r.items() if k != "imported_from"} for r in taken] == rows
    assert {r["imported_from"] for r in taken} == {str(published / "results.csv")}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_campaign_on_a_scheduler_survives_a_killed_worker(tmp_path: Path) -> None:
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="1")
    scheduler = subprocess.Popen(
        ["dask", "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    worker_command = ["dask", "worker", address, "--nthreads", "1", "--no-nanny"]
    worker_command += ["--host", "127.0.0.1", "--no-dashboard"]
    workers = [
        subprocess.Popen(worker_command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(2)
    ]
    try:
        process = campaign(tmp_path, "cluster", [3, 4], "--scheduler", address)
        out = tmp_path / "cluster"
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and len(list(out.glob("runs/*/mission.log"))) < 2:
            time.sleep(0.5)
        assert len(list(out.glob("runs/*/mission.log"))) == 2, "the two runs did not start"
        time.sleep(5.0)  # both missions well under way
        workers[0].send_signal(signal.SIGKILL)
        output, _ = process.communicate(timeout=1500)
        assert process.returncode == 0, output[-3000:]
        rows = read_table(out)
        assert sorted(r["var_seed"] for r in rows) == [3, 4]
        assert all(r["status"] == "ok" for r in rows), [(r["status"], r["reason"]) for r in rows]
        assert all(r["completed"] for r in rows), [r["reason"] for r in rows]
        assert not processes_naming(str(out)), "a mission's nodes outlived the campaign"
    finally:
        for p in (*workers, scheduler):
            p.kill()
            p.wait()


def test_ctrl_c_keeps_what_is_done_and_resume_runs_only_the_rest(tmp_path: Path) -> None:
    out = tmp_path / "resume"
    process = campaign(tmp_path, "resume", [5, 6], "--workers", "1")
    try:
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline and not list(out.glob("runs/*/result.json")):
            time.sleep(0.5)
        assert list(out.glob("runs/*/result.json")), "the first run did not finish"
        process.send_signal(signal.SIGINT)
        output, _ = process.communicate(timeout=180)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, output[-3000:]
    assert "interrupted" in output
    assert [r["var_seed"] for r in read_table(out)] == [5]  # the tables hold what was done
    assert wait_until_gone(str(out)), f"left behind: {processes_naming(str(out))}"
    (first,) = out.glob("runs/*/result.json")
    kept = first.stat().st_mtime_ns
    again = campaign(tmp_path, "resume", [5, 6], "--workers", "1", "--resume")
    output, _ = again.communicate(timeout=900)
    assert again.returncode == 0, output[-3000:]
    assert "(1 already done)" in output
    assert sorted(r["var_seed"] for r in read_table(out)) == [5, 6]
    assert first.stat().st_mtime_ns == kept  # the finished run was not run again


def wait_until_gone(text: str, timeout: float = 60.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not processes_naming(text):
            return True
        time.sleep(0.5)
    return False
