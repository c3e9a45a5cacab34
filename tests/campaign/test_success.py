"""iauv_tools.campaign.success: a run succeeds only when it COMPLETED and the world agrees (held, lifted
5 cm, at speed, within the force limit); each shortfall is named."""

from __future__ import annotations

from typing import Any

import pytest

from iauv_tools.campaign.success import LIFTED_HEIGHT, MIN_SPEED_RATIO, shortfalls


def metrics(**change: Any) -> dict[str, Any]:
    grasp = {"held_at_end": True, "lift_at_end": 0.16, "within_force_limit": True}
    vehicle = {"min_speed_ratio": 0.97}
    for key, value in change.items():
        (grasp if key in grasp else vehicle)[key] = value
    return {"grasp": grasp, "vehicle": vehicle}


def test_a_completed_run_held_lifted_at_speed_and_within_the_limit_succeeds() -> None:
    assert shortfalls("COMPLETED", metrics()) == []
    assert (LIFTED_HEIGHT, MIN_SPEED_RATIO) == (0.05, 0.9)  # the sequencer's 5 cm; the paper's 90%


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ({"held_at_end": False}, "not held at the end"),
        ({"lift_at_end": 0.049}, "lifted 4.9 cm < 5 cm"),
        ({"min_speed_ratio": 0.85}, "forward speed 85% of cruise"),
        ({"within_force_limit": False}, "fingertip force over the limit"),
    ],
)
def test_each_shortfall_of_a_completed_run_is_named(change: dict[str, Any], named: str) -> None:
    assert shortfalls("COMPLETED", metrics(**change)) == [named]


def test_a_run_that_did_not_complete_or_has_no_metrics_fails() -> None:
    assert shortfalls("ABORTED", metrics()) == ["ended ABORTED"]
    assert shortfalls(None, {}) == ["ended without an outcome"]
    assert shortfalls("COMPLETED", {}) == ["no metrics (no bag to judge it from)"]
    assert shortfalls("COMPLETED", metrics(min_speed_ratio=float("nan"))) == ["forward speed nan% of cruise"]
