"""Every process scripts/iauv starts uses the Fast DDS profile config/fastdds.xml (shared memory with big
segments, UDP on loopback only)."""

from __future__ import annotations

import pytest

from iauv_tools.environment import REPO, runtime_env

PROFILE = REPO / "config" / "fastdds.xml"


def test_every_process_scripts_iauv_starts_uses_the_profile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FASTRTPS_DEFAULT_PROFILES_FILE", raising=False)
    assert runtime_env()["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(PROFILE)
