"""Lockstep is reproducible by construction (issue 17, finding 2): two missions with the same seed and
configuration record bit-identical stack outputs and ground truth, message by message, also while a
CPU-heavy job runs beside the second one. The missions are cut short (TRACKING may last 1.5 s: the abort
comes at about 6 s of sim time, after the camera, the pose estimator and the object track have been in
the loop for 2 s).

Compared: every recorded topic but the ones that carry wall-clock values by design (diagnostics and
readiness stamps, simulator/info's session, rosout) and the planner's `planning_time` field, the wall
time it took, each message in canonical CDR (deserialised and serialised again: the middleware leaves
its alignment padding uninitialised, so the raw bytes of equal messages can differ there). The missions
end at different wall instants, so the runs are compared over the ticks both recorded.
"""

from __future__ import annotations

import multiprocessing
import subprocess
from collections import defaultdict
from pathlib import Path

import pytest
from iauv_common.message_definitions import stack_typestore

from iauv_tools.bags.read import iter_messages
from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
SHORT = """
mission: {post_completion_time: 0.5}
parameters:
  sequencer: {phases: {timeouts: {NAVIGATION: 60.0, TRACKING: 1.5, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}}}
"""
WALL_CLOCK_TOPICS = ("diagnostics", "stack/node_ready", "stack/ready", "simulator/info", "/rosout")
PLANS = ("/iauv/grasp/plan", "/iauv/grasp/plan_object")


def run(out: Path, config: Path) -> None:
    result = subprocess.run(
        [IAUV, "mission", "--config", str(config), "--out", str(out), "--quiet", "--no-report", "--seed", "7"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert (out / "mission.json").is_file(), result.stderr[-3000:]


def recorded(bag: Path) -> dict[str, list[bytes]]:
    store = stack_typestore()
    messages: dict[str, list[bytes]] = defaultdict(list)
    for m in iter_messages(bag, None):
        if any(t in m.topic for t in WALL_CLOCK_TOPICS):
            continue
        message = store.deserialize_cdr(m.data, m.msgtype)
        if m.topic in PLANS:
            message.planning_time = 0.0
        topic = m.topic
        if topic == "/tf":  # two publishers (simulator, navigation) whose messages interleave as they come
            topic = f"/tf from {message.transforms[0].header.frame_id} to {message.transforms[0].child_frame_id}"
        messages[topic].append(store.serialize_cdr(message, m.msgtype))
    return messages


def burn(seconds: float) -> None:
    import time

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
        run(tmp_path / "second", config)
    finally:
        for burner in burners:
            burner.terminate()
            burner.join()
    first, second = recorded(tmp_path / "first" / "bag"), recorded(tmp_path / "second" / "bag")
    assert set(first) == set(second)
    assert len(first["/iauv/joint_states"]) > 500 and len(first["/iauv/perception/object_pose"]) > 10
    for topic in sorted(first):
        common = min(len(first[topic]), len(second[topic]))
        assert common >= 0.9 * max(len(first[topic]), len(second[topic])), topic
        differing = [k for k in range(common) if first[topic][k] != second[topic][k]]
        assert not differing, f"{topic}: message {differing[0]} of {common} differs"
