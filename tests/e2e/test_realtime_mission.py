"""A realtime mission (issue 13): the simulator runs free on the wall clock, at realtime_factor 0.25 (a
quarter of real time: the stack's nodes need about 27 ms of CPU per 10 ms tick on 2 cores, so the
factor leaves room on a CI machine running another job). The mission ends in one final phase with its
reason, and the timing figures (unanswered ticks, ticks answered within a period, command latency and
age, tick jitter) are in mission.json, in metrics.json and in the summary; every thrust command the
simulator took was finite. Nothing here asserts speed: how many ticks were answered in time is the
machine's business, the benchmark's figure (`scripts/iauv bench mission`)."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import pytest
from iauv_common.message_definitions import stack_typestore
from rosbags.highlevel import AnyReader

from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CONFIG = """
parameters:
  simulator: {realtime_factor: 0.25}
"""


def test_a_realtime_mission_ends_in_a_final_phase_and_reports_its_timing(tmp_path: Path) -> None:
    config = tmp_path / "realtime.yaml"
    config.write_text(CONFIG)
    out = tmp_path / "mission"
    result = subprocess.run(
        [IAUV, "mission", "--stepping", "realtime", "--config", str(config), "--out", str(out), "--sensors", "noisy"],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    outcome = json.loads((out / "mission.json").read_text())
    assert outcome["stepping"] == "realtime"
    assert outcome["phase"] in ("COMPLETED", "ABORTED") and outcome["reason"], outcome
    print(f"realtime 0.25: {outcome['phase']} ({outcome['reason']}), timing {outcome['timing']}")
    timing = outcome["timing"]
    assert timing["ticks"] > 1000
    assert 0 <= timing["unanswered_ticks"] <= timing["ticks"]
    assert 0 <= timing["ticks_answered_in_time"] <= timing["ticks"]
    for name in ("command_latency_ms", "command_age_ms", "tick_jitter_ms"):
        assert all(math.isfinite(timing[name][p]) for p in ("p50", "p99", "max")), (name, timing[name])
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["timing"] == timing
    assert f"ticks {timing['ticks']}: {timing['unanswered_ticks']} unanswered" in result.stderr + result.stdout
    store = stack_typestore()
    with AnyReader([out / "bag"], default_typestore=store) as reader:
        thrust = [c for c in reader.connections if c.topic == "/iauv/thrusters/command_stamped"]
        commands = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(connections=thrust)]
    assert len(commands) > 1000
    assert all(math.isfinite(v) for m in commands for v in m.thrust)
