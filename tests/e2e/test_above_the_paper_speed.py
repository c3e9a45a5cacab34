"""Above the paper's fastest speed (issue 15, target 2; seed 1, noisy sensors; docs/results.md, "Above
the paper's speed").

At 0.30 m/s the grasp takes no more of the vehicle's travel than at 0.25 m/s
(reference.grasp_design_speed) and the mission completes with the object lifted and held. Before, this
mission aborted in LIFTING ("grasp slipping"): the grasp lasted 2.8 s, the vehicle moved 0.84 m
meanwhile (0.65 m at 0.25 m/s), the lift began with the object 0.43 m behind the shoulder instead of
0.2 m, and following it there turned the wrist (joints 5 and 7 by 0.8 and 1 rad in 0.8 s) until the
hand pushed the object 5 cm aside and let go of it on the floor.

At 0.35 m/s, with the joint gains from each joint's own inertia (arm.joint_gain_inertia diagonal), the
hand aligned over the object only after 3.96 s of positioning, the wrist's reference at its speed
limit in 18% of those ticks, and the grasp slipped in the lift; with the gains from the whole M(q) it
aligns after 3.37 s, never at the limit, and the mission completes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from iauv_tools.campaign.success import shortfalls
from tests.support.missions import phase_start, run_configured_mission

pytestmark = [pytest.mark.process, pytest.mark.e2e]
SPEED = 0.3  # [m/s]
CONFIG = "mission: {post_completion_time: 0.5}\n"


def assert_succeeded(run: dict[str, Any]) -> None:
    """Success as a campaign judges it (iauv_tools.campaign.success)."""
    metrics = run["metrics"]
    missing = shortfalls(metrics["final_phase"], metrics)
    assert not missing, (missing, metrics["final_reason"], run["stderr"][-3000:])


def test_at_0_30_m_s_the_grasp_is_as_short_in_travel_as_at_0_25_and_the_object_is_lifted(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, speed=SPEED)
    assert_succeeded(run)
    grasping = phase_start(run["transitions"], "LIFTING") - phase_start(run["transitions"], "GRASPING")
    # 0.65 m at 0.25 m/s (2.6 s of grasp), 0.84 m here before the grasp was timed for the speed
    assert SPEED * grasping < 0.75, grasping


def test_at_0_35_m_s_the_hand_aligns_in_time_and_the_object_is_lifted(tmp_path: Path) -> None:
    run = run_configured_mission(tmp_path, CONFIG, speed=0.35)
    assert_succeeded(run)
    positioning = phase_start(run["transitions"], "GRASPING") - phase_start(run["transitions"], "POSITIONING")
    assert positioning < 3.7, positioning  # 3.96 s with the diagonal's gains, 3.37 s with M(q)'s
