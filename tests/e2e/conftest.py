"""Missions run once per session and shared by the tests that read their output (lockstep and seeded,
so a run is reproducible)."""

from __future__ import annotations

from typing import Any

import pytest

from tests.support.missions import MissionRunner, run_mission


@pytest.fixture(scope="session")
def missions(tmp_path_factory: pytest.TempPathFactory) -> MissionRunner:
    """missions(sensors, speed): the result of that mission, run on first request."""
    cache: dict[tuple[str, float], dict[str, Any]] = {}

    def get(sensors: str, speed: float) -> dict[str, Any]:
        if (sensors, speed) not in cache:
            cache[(sensors, speed)] = run_mission(tmp_path_factory.mktemp(f"mission-{sensors}-{speed}"), speed, sensors)
        return cache[(sensors, speed)]

    return get
