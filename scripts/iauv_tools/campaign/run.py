"""One run of a campaign, on whichever Dask worker gets it: `scripts/iauv mission` in a folder of its
own and a ROS domain of its own (the mission leases one: the worker's environment has no
ROS_DOMAIN_ID), and the run's result row.

The mission is a child process in a session of its own that dies with the worker (iauv_tools.parent_death):
a worker killed mid-run leaves no mission behind, and Dask hands the run to another worker, which
starts it again from nothing. A mission that outlives its wall timeout is interrupted (SIGINT, as a
user's Ctrl-C: it stops its processes and writes what it has), then killed. A campaign that is
interrupted stops the missions under way on every worker (`stop_runs_under_way`, through
`Client.run`) and waits until they and their nodes are gone; their runs give no row, and `--resume`
runs them again.
"""

from __future__ import annotations

import asyncio
import contextlib
import hashlib
import json
import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path
from typing import Any

import yaml
from iauv_common.atomic_files import write_json_atomically, write_text_atomically

from iauv_tools.campaign.success import shortfalls
from iauv_tools.parent_death import terminated_with_parent

IAUV = Path(__file__).resolve().parents[2] / "iauv"  # this checkout's entrypoint, on every worker
RESULT = "result.json"
ATTEMPT = "attempt"  # host and pid of the mission under way
CANCELLED = "cancelled"  # the campaign stopped this run: it gives no row
STOP_GRACE = 30.0  # [s] from SIGINT to SIGKILL
_UNDER_WAY: dict[Path, subprocess.Popen] = {}  # this worker's missions, by run folder


class RunCancelledError(RuntimeError):
    """The campaign was interrupted while this run's mission was under way."""


def run_directory(root: Path, run: dict[str, Any]) -> Path:
    return root / "runs" / f"{run['index']:04d}-{run['run_id']}"


def finished_result(root: Path, run: dict[str, Any]) -> dict[str, Any] | None:
    """The row of a run that already ended (for --resume), or None."""
    path = run_directory(root, run) / RESULT
    if path.is_file():
        return json.loads(path.read_text())
    return None


def wait_for_previous_attempt(folder: Path, timeout: float = 2 * STOP_GRACE) -> None:
    """Wait until the mission of an attempt whose worker died has stopped (it got SIGTERM then)."""
    path = folder / ATTEMPT
    if not path.is_file():
        return
    host, pid = path.read_text().split()
    if host != socket.gethostname():
        return
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.kill(int(pid), 0)
        except ProcessLookupError:
            return
        time.sleep(0.2)
    os.killpg(int(pid), signal.SIGKILL)


def stop_leftovers(folder: Path) -> None:
    """SIGKILL every process of this machine whose command line names the run's folder: the nodes of a
    mission that died before it could stop them (they run in sessions of their own)."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            command = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if str(folder) in command:
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(entry.name), signal.SIGKILL)


async def stop_runs_under_way(grace: float = STOP_GRACE) -> int:
    """On a worker (`Client.run`): interrupt the missions under way as Ctrl-C does, wait up to `grace`
    seconds for them to stop their nodes, then kill what is left of them; returns how many there were.
    Their runs raise RunCancelledError instead of giving a row."""
    under_way = list(_UNDER_WAY.items())
    for folder, process in under_way:
        (folder / CANCELLED).touch()
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGINT)
    deadline = time.monotonic() + grace
    while any(process.poll() is None for _, process in under_way) and time.monotonic() < deadline:
        await asyncio.sleep(0.2)
    for folder, process in under_way:
        if process.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)
        stop_leftovers(folder)
    return len(under_way)


def _stop(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGINT)
        process.wait(STOP_GRACE)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    except ProcessLookupError:
        pass


def run_mission(run: dict[str, Any], root: str, keep_bags: str) -> dict[str, Any]:
    """Run one mission and return its row (also written to the run's result.json)."""
    folder = run_directory(Path(root), run)
    done = finished_result(Path(root), run)
    if done is not None:
        return done
    if folder.exists():  # a run cut short on a worker that died: start it again, once its mission is gone
        wait_for_previous_attempt(folder)
        stop_leftovers(folder)
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    write_json_atomically(folder / "run.json", run)
    write_text_atomically(folder / "config.yaml", yaml.safe_dump(run["config"], sort_keys=False))
    mission = folder / "mission"
    command = [str(IAUV), "mission", *run["arguments"], "--config", str(folder / "config.yaml")]
    command += ["--out", str(mission), "--quiet"]
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    started = time.monotonic()
    timed_out = False
    with open(folder / "mission.log", "w") as log:
        process = subprocess.Popen(
            command,
            stdout=log,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
            preexec_fn=terminated_with_parent(),
        )
        write_text_atomically(folder / ATTEMPT, f"{socket.gethostname()} {process.pid}\n")
        _UNDER_WAY[folder] = process
        try:
            returncode = process.wait(run["wall_timeout"])
        except subprocess.TimeoutExpired:
            timed_out = True
            _stop(process)
            returncode = process.returncode
        except BaseException:
            _stop(process)
            raise
        finally:
            _UNDER_WAY.pop(folder, None)
    if (folder / CANCELLED).exists():
        raise RunCancelledError(f"{folder.name}: the campaign was interrupted")
    row = result_row(run, folder, returncode, timed_out, time.monotonic() - started)
    keep = keep_bags == "all" or (keep_bags == "failed" and not row["success"])
    if not keep and (mission / "bag").exists():
        shutil.rmtree(mission / "bag")
    row["bag"] = str((mission / "bag").relative_to(root)) if (mission / "bag").exists() else ""
    write_json_atomically(folder / RESULT, row)
    return row


def _get(tree: Any, *path: str) -> Any:
    for key in path:
        if not isinstance(tree, dict) or key not in tree:
            return None
        tree = tree[key]
    return tree


def variable_columns(variables: dict[str, Any]) -> dict[str, Any]:
    """A run's variables as table columns (var_NAME; vectors as JSON text)."""
    return {f"var_{k}": (json.dumps(v) if isinstance(v, list) else v) for k, v in sorted(variables.items())}


def mission_digest(run: dict[str, Any]) -> str:
    """What the run's mission is given, its arguments and its --config, as 12 hex digits: two campaigns
    whose runs have the same variables (the same run ids) and other settings differ in it."""
    text = json.dumps({"arguments": list(run["arguments"]), "config": run["config"]}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def identity_columns(run: dict[str, Any]) -> dict[str, Any]:
    """The columns that say which run a row is: its id, index, variables and mission digest."""
    return {
        "run_id": run["run_id"],
        "index": run["index"],
        **variable_columns(run["variables"]),
        "mission_digest": mission_digest(run),
    }


def result_row(run: dict[str, Any], folder: Path, returncode: int, timed_out: bool, wall: float) -> dict[str, Any]:
    """The run's row: its variables, outcome, the mission's figures (None where the run has none)."""
    mission = folder / "mission"
    outcome_file, metrics_file = mission / "mission.json", mission / "metrics.json"
    outcome = json.loads(outcome_file.read_text()) if outcome_file.is_file() else {}
    metrics = json.loads(metrics_file.read_text()) if metrics_file.is_file() else {}
    transitions = [t["phase"] for t in outcome.get("transitions", []) if t["phase"] != "RESTART"]
    final = outcome.get("phase")
    if timed_out:
        status, final = "timeout", final or "TIMEOUT"
    elif not outcome:
        status, final = "error", "ERROR"
    else:
        status = "ok"
    forces = _get(metrics, "grasp", "finger_force_max")
    missing = shortfalls(final, metrics)
    log = folder / "mission.log"
    row: dict[str, Any] = {
        **identity_columns(run),
        "status": status,
        "outcome": final,
        "completed": final == "COMPLETED",
        "success": not missing,
        "shortfalls": "; ".join(missing),
        "reason": outcome.get("reason") or (log.read_text()[-500:] if log.is_file() and status != "ok" else ""),
        "aborted_in": transitions[-2] if final == "ABORTED" and len(transitions) >= 2 else "",
        "returncode": returncode,
        "lift_at_end": _get(metrics, "grasp", "lift_at_end"),
        "held_at_end": _get(metrics, "grasp", "held_at_end"),
        "max_x_error": _get(metrics, "vehicle", "pose_error", "x", "max_abs"),
        "max_finger_force": max(forces) if forces else None,
        "arm_error_rms": _get(metrics, "arm", "overall", "rms"),
        "pose_error_median": _get(metrics, "perception", "position_error_median"),
        "pose_error_p95": _get(metrics, "perception", "position_error_p95"),
        "pose_angle_error_median": _get(metrics, "perception", "angle_error_median"),
        "unanswered_ticks": _get(outcome, "timing", "unanswered_ticks"),
        "command_latency_p99_ms": _get(outcome, "timing", "command_latency_ms", "p99"),
        "real_time_factor": _get(outcome, "timing", "real_time_factor_over_run"),
        "sim_time": outcome.get("sim_time"),
        "wall_time": wall,
        "host": socket.gethostname(),
        "folder": str(folder.relative_to(folder.parents[1])),
    }
    return row
