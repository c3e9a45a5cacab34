"""A mission bag is read with the cyclic garbage collector paused (iauv_mission.report.series)."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from pathlib import Path

import pytest
from iauv_mission.report import series
from iauv_mission.report.series import collector_paused, load_series


@pytest.fixture
def collector_on() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.enable()
    yield
    if not was_enabled:
        gc.disable()


def test_the_collector_is_off_in_the_block_and_on_again_after_it(collector_on: None) -> None:
    with collector_paused():
        assert not gc.isenabled()
    assert gc.isenabled()


def test_the_collector_is_on_again_when_the_block_raises(collector_on: None) -> None:
    with pytest.raises(KeyError), collector_paused():
        raise KeyError("a broken bag")
    assert gc.isenabled()


def test_a_collector_that_was_off_stays_off(collector_on: None) -> None:
    gc.disable()
    with collector_paused():
        pass
    assert not gc.isenabled()


def test_the_messages_are_read_and_the_series_built_with_the_collector_paused(
    collector_on: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: list[bool] = []

    def read_messages(bag: Path, until_ns: int | None = None) -> tuple[dict, int]:
        seen.append(gc.isenabled())
        return {}, 0  # no ground truth: load_series refuses the bag

    monkeypatch.setattr(series, "read_messages", read_messages)
    with pytest.raises(ValueError, match="no /iauv/ground_truth/odom"):
        load_series(Path("bag"))
    assert seen == [False]
    assert gc.isenabled()
