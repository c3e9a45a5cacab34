"""`scripts/iauv conformance` (iauv_tools.conformance, issue 14): it passes against our simulator in
both stepping modes, and fails, naming the item, against deliberately broken variants (a wrong rate,
a wrong frame, a tick without joint_states, a non-finite command accepted); with --expect-restart it
follows our simulator stopped and started again mid-run."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from iauv_common import contract
from iauv_common.ros.qos import RELIABLE
from rosgraph_msgs.msg import Clock

from iauv_tools.conformance.checks import Item, Observations, judge
from iauv_tools.environment import REPO
from tests.support.ros_harness import Recorder, harness, wait_for

pytestmark = [pytest.mark.process, pytest.mark.e2e]
IAUV = str(REPO / "scripts" / "iauv")
NAMESPACE = ["--ros-args", "-r", "__ns:=/iauv"]


def stop_process(process: subprocess.Popen) -> None:
    process.send_signal(signal.SIGINT)
    try:
        process.wait(30)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def conformance(simulator: list[str], *options: str) -> subprocess.CompletedProcess[str]:
    """Start `simulator`, run the kit against it, stop it."""
    process = subprocess.Popen(simulator, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        return subprocess.run(
            [IAUV, "conformance", "--duration", "4", *options], capture_output=True, text=True, timeout=300
        )
    finally:
        stop_process(process)


def ours(*parameters: str) -> list[str]:
    return [IAUV, "run", "iauv_sim", "simulator", *NAMESPACE, *(a for p in parameters for a in ("-p", p))]


def broken(variant: str) -> list[str]:
    return [sys.executable, "-m", "tests.support.broken_simulator", variant, *NAMESPACE]


@pytest.mark.parametrize("stepping", ["lockstep", "realtime"])
def test_our_simulator_passes_in_both_stepping_modes(stepping: str) -> None:
    # realtime at a quarter of real time: the kit's sim/wall item must hold on a loaded machine too
    result = conformance(ours(f"stepping:={stepping}", "realtime_factor:=0.25"), "--stepping", stepping)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "FAIL" not in result.stdout and "items pass" in result.stdout


@pytest.mark.parametrize(
    ("simulator", "item"),
    [
        (ours("sensors.imu.rate:=50.0"), "imu/data: rate"),
        (broken("wrong_frame"), "imu/data: frame"),
        (broken("missing_tick"), "joint_states: no tick missing"),
        (broken("nan_accepted"), "a non-finite thrust command is rejected"),
    ],
    ids=["wrong_rate", "wrong_frame", "missing_tick", "nan_accepted"],
)
def test_a_broken_simulator_fails_and_the_report_names_the_item(simulator: list[str], item: str) -> None:
    result = conformance(simulator, "--stepping", "lockstep")
    assert result.returncode == 1, result.stdout + result.stderr
    failed = [line for line in result.stdout.splitlines() if line.startswith("FAIL")]
    assert any(item in line for line in failed), result.stdout


def rejected(watcher: Recorder) -> int:
    """The simulator's count of rejected commands on its newest diagnostics."""
    messages = watcher.get(contract.DIAGNOSTICS)
    if not messages:
        return 0
    return sum(int(v.value) for status in messages[-1].status for v in status.values if v.key.startswith("rejected "))


def sim_seconds(watcher: Recorder) -> float:
    clocks = watcher.get(contract.CLOCK)
    return clocks[-1].clock.sec + clocks[-1].clock.nanosec * 1e-9 if clocks else 0.0


def test_a_simulator_restarted_while_the_kit_runs_passes_the_restart_items(tmp_path: Path) -> None:
    """Our simulator stopped and started again mid-run: sim time goes back to 0, a new session, the
    handshake again, ticks answered after it."""
    first_log = tmp_path / "first.log"
    with open(first_log, "w") as log:
        first = subprocess.Popen(ours(), stdout=log, stderr=subprocess.STDOUT)
    kit = subprocess.Popen(
        [IAUV, "conformance", "--duration", "40", "--stepping", "lockstep", "--expect-restart"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    second = None
    try:
        # The first world runs until the kit has what it judges before the restart: its non-finite
        # command counted on diagnostics, and 3 s of sim time for the rates (a fixed wall-clock wait
        # was too short on a loaded machine).
        with harness() as h:
            watcher = h.add(
                Recorder(
                    h.context, {contract.DIAGNOSTICS: (DiagnosticArray, RELIABLE), contract.CLOCK: (Clock, RELIABLE)}
                )
            )
            assert wait_for(lambda: rejected(watcher) > 0 and sim_seconds(watcher) >= 3.0, timeout=180), (
                first_log.read_text()[-3000:]
            )
        stop_process(first)
        second = subprocess.Popen(ours(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        output, errors = kit.communicate(timeout=300)
    finally:
        for process in (first, second, kit):
            if process is not None and process.poll() is None:
                stop_process(process)
    restart = [line for line in output.splitlines() if "restart:" in line]
    assert len(restart) == 5 and all(line.startswith("PASS") for line in restart), output + errors
    assert kit.returncode == 0, output + errors


def test_a_restart_that_never_came_fails_when_one_was_expected() -> None:
    ticks = list(range(0, 100, 10))
    items = judge(Observations(ticks=ticks, clock=ticks), "lockstep", {}, expect_restart=True)
    restart = [i for i in items if i.name.startswith("restart:")]
    assert [(i.name, i.passed) for i in restart] == [("restart: sim time goes back", False)]


def test_no_simulator_is_one_line_and_status_2() -> None:
    result = subprocess.run([IAUV, "conformance", "--wait", "2"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "no simulator ready within 2 s" in result.stderr


def test_the_judgement_of_a_silent_world_fails_every_item_it_can_check() -> None:
    items = judge(Observations(), "lockstep", {})
    assert all(isinstance(i, Item) for i in items)
    assert [i.name for i in items if i.passed is True] == []
    assert next(i for i in items if i.name == "simulator/info").measured == "not published"


def clock(ticks: list[int], clocks: list[int]) -> Item:
    observed = Observations(ticks=ticks, clock=clocks)
    return next(i for i in judge(observed, "realtime", {}) if i.name == "/clock")


def test_a_tick_without_its_clock_fails_inside_the_received_window_only() -> None:
    ticks = list(range(0, 100, 10))
    assert clock(ticks, ticks).passed is True
    # the probe stopped between the last tick's /clock and its joint_states, or matched /clock late
    assert clock(ticks, ticks[1:-1]).passed is True
    gap = clock(ticks, [t for t in ticks if t != 50])
    assert gap.passed is False and gap.measured == "1 ticks without their /clock"
    assert clock(ticks, []).measured == "not published"
