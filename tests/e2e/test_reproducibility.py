"""Lockstep is reproducible by construction (issue 17, finding 2): two missions with the same seed and
configuration record bit-identical stack outputs and ground truth, message by message, also while a
CPU-heavy job runs beside the second one and its whole stack is stopped for 0.8 s (SIGSTOP, then SIGCONT),
as a machine loaded by two campaign missions and a test suite once stalled it for 1 s: its command writers
stay alive by DDS liveliness, so the simulator awaits them (docs/interfaces.md, "Stepping"); before, the
tick was stepped unanswered after lockstep_timeout and the run differed. The stall stays under Fast DDS's
shared-memory health check (1 s): a stack stopped for 1.5 s had its port taken for dead and a tick's
messages dropped, so that nothing answered it (2 of 5 runs beside three more CPU burners, and once in CI);
config/fastdds.xml says why that check keeps its default. The missions are cut short
(TRACKING may last 1.5 s: the abort comes at about 6 s of sim time, after the camera, the pose estimator
and the object track have been in the loop for 2 s).

Compared: every recorded topic but the ones that carry wall-clock values by design (diagnostics and
readiness stamps, simulator/info's session, rosout) and the planner's `planning_time` field, the wall
time it took, each message in canonical CDR (deserialised and serialised again: the middleware leaves
its alignment padding uninitialised, so the raw bytes of equal messages can differ there). The missions
end at different wall instants, so the runs are compared over the ticks both recorded. The simulator's
best-effort sensor topics (contract: qos_profile_sensor_data) are compared by stamp: a loaded recorder may
miss a sample of them (a 300 kB camera frame and its camera_info, once in a fresh-clone run), which is the
transport's loss, not the run's; every stamp both bags hold must carry the same message, and at most 2% may
be missing. Reliable topics (the tick, ground truth, every stack output) are compared in sequence.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import time
from collections import defaultdict
from pathlib import Path

import pytest
from iauv_common.message_definitions import stack_typestore
from iauv_common.parameter_files import package_defaults

from iauv_tools.bags.read import iter_messages
from tests.e2e.test_mission_lifecycle import kill_leftovers, processes_naming, wait_for
from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
SHORT = """
mission: {post_completion_time: 0.5}
parameters:
  sequencer: {phases: {timeouts: {NAVIGATION: 60.0, TRACKING: 1.5, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}}}
"""
WALL_CLOCK_TOPICS = ("diagnostics", "stack/node_ready", "stack/ready", "simulator/info", "/rosout")
PLANS = ("/iauv/grasp/plan", "/iauv/grasp/plan_object")
TICK = package_defaults("iauv_sim", "scenario")["control_period"]  # [s]


def run(out: Path, config: Path, stall: float = 0.0) -> None:
    """A mission; with `stall`, its stack's process stopped for `stall` wall seconds 3 s after tick 0."""
    command = [IAUV, "mission", "--config", str(config), "--out", str(out), "--quiet", "--no-report", "--seed", "7"]
    mission = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        if stall:
            log = out / "logs" / "simulator.log"
            assert wait_for(lambda: log.exists() and "first tick: stepping" in log.read_text(), 300)
            time.sleep(3.0)
            stack = processes_naming("iauv_common/container", str(out))
            assert len(stack) == 1 and mission.poll() is None, stack
            os.kill(stack[0], signal.SIGSTOP)
            time.sleep(stall)
            os.kill(stack[0], signal.SIGCONT)
        _, errors = mission.communicate(timeout=900)
    finally:
        kill_leftovers(out)
    assert (out / "mission.json").is_file(), errors[-3000:]


def recorded(bag: Path) -> tuple[dict[str, list[bytes]], dict[str, dict[int, bytes]]]:
    """Reliable topics' messages in order, and best-effort ones by header stamp [ns]."""
    store = stack_typestore()
    messages: dict[str, list[bytes]] = defaultdict(list)
    stamped: dict[str, dict[int, bytes]] = defaultdict(dict)
    for m in iter_messages(bag, None):
        if any(t in m.topic for t in WALL_CLOCK_TOPICS):
            continue
        message = store.deserialize_cdr(m.data, m.msgtype)
        if m.topic in PLANS:
            message.planning_time = 0.0
        topic = m.topic
        if topic == "/tf":  # two publishers (simulator, navigation) whose messages interleave as they come
            topic = f"/tf from {message.transforms[0].header.frame_id} to {message.transforms[0].child_frame_id}"
        data = store.serialize_cdr(message, m.msgtype)
        if "reliability: best_effort" in m.offered_qos and "reliability: reliable" not in m.offered_qos:
            stamped[topic][message.header.stamp.sec * 10**9 + message.header.stamp.nanosec] = data
        else:
            messages[topic].append(data)
    return messages, stamped


def burn(seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        sum(i * i for i in range(10_000))


def test_two_runs_with_the_same_seed_record_the_same_bytes_also_on_a_loaded_machine(tmp_path: Path) -> None:
    config = tmp_path / "short.yaml"
    config.write_text(SHORT)
    run(tmp_path / "first", config)
    burners = [multiprocessing.Process(target=burn, args=(600.0,)) for _ in range(2)]
    for burner in burners:
        burner.start()
    try:
        run(tmp_path / "second", config, stall=0.8)
    finally:
        for burner in burners:
            burner.terminate()
            burner.join()
    # The stalled stack was awaited, and every tick reached it: checked first, since a tick stepped
    # unanswered is what makes the runs differ.
    timing = json.loads((tmp_path / "second" / "mission.json").read_text())["timing"]
    assert timing["unanswered_ticks"] == 0, timing
    (first, first_stamped), (second, second_stamped) = (
        recorded(tmp_path / "first" / "bag"),
        recorded(tmp_path / "second" / "bag"),
    )
    assert set(first) == set(second) and set(first_stamped) == set(second_stamped)
    assert "/iauv/camera/image_raw" in first_stamped  # the sensor topics are compared, by stamp
    for topic in sorted(first_stamped):
        a, b = first_stamped[topic], second_stamped[topic]
        until = min(max(a), max(b))  # the runs end at different ticks
        a, b = {t: d for t, d in a.items() if t <= until}, {t: d for t, d in b.items() if t <= until}
        assert len(set(a) ^ set(b)) <= 0.02 * max(len(a), len(b)), f"{topic}: {len(set(a) ^ set(b))} samples missing"
        differing = sorted(t for t in set(a) & set(b) if a[t] != b[t])
        assert not differing, f"{topic}: the message of stamp {differing[0]} differs"
    assert len(first["/iauv/joint_states"]) > 500 and len(first["/iauv/perception/object_pose"]) > 10
    # Both ended alike (phases and their sim times), and both bags hold the run until its end: how many ticks
    # follow it while the nodes stop is the machine's business, so the rest is compared over what both hold.
    endings = [
        json.loads((tmp_path / name / "mission.json").read_text())["transitions"] for name in ("first", "second")
    ]
    assert endings[0] == endings[1]
    end_ticks = round(endings[0][-1]["time"] / TICK)
    assert min(len(first["/iauv/joint_states"]), len(second["/iauv/joint_states"])) > end_ticks
    for topic in sorted(first):
        common = min(len(first[topic]), len(second[topic]))
        assert common > 0 or not max(len(first[topic]), len(second[topic])), topic
        differing = [k for k in range(common) if first[topic][k] != second[topic][k]]
        assert not differing, f"{topic}: message {differing[0]} of {common} differs"
