"""The realtime targets of issue 13: `scripts/iauv mission --stepping realtime` at 0.25 m/s with noisy
sensors and recording on, the simulator free-running at realtime_factor 1.0 (the target) and 0.5 and
0.25 (what 2 cores hold). Per factor: whether the mission completed, the share of ticks that got all
three commands within one control period of their joint_states (the target's figure: before the
simulator stepped the tick or after, then acting a tick later) and the share that got them before the
step (the simulator's own physics and publishing before joint_states leave the stack less than a
period for that), unanswered ticks, command age and
latency p99, what the recorder lost (ticks the simulator stepped against joint_states and IMU samples
in the bag) and the non-finite commands the simulator rejected.
"""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path

from iauv_common.message_definitions import stack_typestore
from iauv_common.parameter_files import package_defaults

from iauv_tools.bags.read import iter_messages
from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
FACTORS = (1.0, 0.5, 0.25)
PERIOD_NS = round(package_defaults("iauv_sim", "scenario")["control_period"] * 1e9)


def run_mission(out: Path, factor: float) -> dict[str, float]:
    config = out.with_suffix(".yaml")
    config.write_text(f"parameters:\n  simulator: {{realtime_factor: {factor}}}\n")
    command = [IAUV, "mission", "--stepping", "realtime", "--sensors", "noisy", "--speed", "0.25"]
    subprocess.run([*command, "--config", str(config), "--out", str(out), "--quiet"], check=False)
    outcome = json.loads((out / "mission.json").read_text())
    timing = outcome["timing"]
    ticks = max(1, timing["ticks"])
    lost = missing_ticks(out / "bag", ("/iauv/joint_states", "/iauv/imu/data"))
    non_finite = sum(count for key, count in timing["rejected"].items() if "non-finite" in key)
    return {
        "completed": float(outcome["phase"] == "COMPLETED"),
        "sim time [s]": outcome["sim_time"],
        "ticks answered before their step [%]": 100.0 * timing["ticks_answered_in_time"] / ticks,
        "ticks answered within a period of their joint_states [%]": 100.0
        * timing["ticks_answered_within_a_period"]
        / ticks,
        "unanswered ticks": float(timing["unanswered_ticks"]),
        "command age p99 [ms]": timing["command_age_ms"]["p99"],
        "command latency p99 [ms]": timing["command_latency_ms"]["p99"],
        "joint_states lost by the recorder": float(lost["/iauv/joint_states"]),
        "IMU samples lost by the recorder (best effort)": float(lost["/iauv/imu/data"]),
        "non-finite commands rejected": float(non_finite),
    }


def missing_ticks(bag: Path, topics: tuple[str, ...]) -> dict[str, int]:
    """Per topic published at every tick: the ticks from t = 0 to its last recorded one that the bag lacks."""
    store = stack_typestore()
    stamps: dict[str, set[int]] = {topic: set() for topic in topics}
    for message in iter_messages(bag, set(topics)):
        header = store.deserialize_cdr(message.data, message.msgtype).header
        stamps[message.topic].add(header.stamp.sec * 10**9 + header.stamp.nanosec)
    return {topic: (max(s) // PERIOD_NS + 1 - len(s)) if s else 0 for topic, s in stamps.items()}


def run() -> dict[str, float]:
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as folder:
        for factor in FACTORS:
            for name, value in run_mission(Path(folder) / f"factor-{factor:g}", factor).items():
                figures[f"realtime x{factor:g}: {name}"] = value
    return figures
