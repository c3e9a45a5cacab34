"""A --config reaches every node that uses a value (issue 12): with the gripper's force setpoint at 12 N
and the grip fraction at 0.9, the sequencer's grip test waits for 0.9 × 12 N, which the 12 N grip gives,
so the mission goes on to LIFTING (when the sequencer kept the package default, 0.9 × 15 N = 13.5 N, it
never came and GRASPING timed out). The paper's even grip (balance_floor 1.0): every finger presses
with the whole grip, and a grip fraction of 0.9 is above the default balance's floor, which the mission
refuses (tests/launch/test_mission_config.py)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CONFIG = """
mission: {post_completion_time: 0.5}
parameters:
  control: {gripper: {force_setpoint: 12.0, balance_floor: 1.0}}
  sequencer: {phases: {grip_fraction: 0.9}}
"""


def test_a_configured_force_setpoint_and_grip_fraction_carry_the_mission_to_lifting(tmp_path: Path) -> None:
    config = tmp_path / "grip.yaml"
    config.write_text(CONFIG)
    out = tmp_path / "mission"
    result = subprocess.run(
        [IAUV, "mission", "--config", str(config), "--out", str(out), "--quiet", "--no-report", "--seed", "3"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert (out / "mission.json").is_file(), result.stderr[-3000:]
    phases = [t["phase"] for t in json.loads((out / "mission.json").read_text())["transitions"]]
    assert "LIFTING" in phases, (phases, result.stderr[-3000:])
    assert "force_setpoint: 12.0" in (out / "params" / "control.yaml").read_text()
    assert "grip_fraction: 0.9" in (out / "params" / "sequencer.yaml").read_text()
