"""Every process scripts/iauv starts uses the Fast DDS profile config/fastdds.xml (shared memory with big
segments, UDP on loopback only, discovery announcements that let processes started seconds apart find
each other at once), and Fast DDS accepts it: a profile it cannot parse is only logged (on standard output),
and the process goes on with Fast DDS's defaults."""

from __future__ import annotations

import subprocess
import sys

import pytest

from iauv_tools.environment import REPO, runtime_env

pytestmark = pytest.mark.process

PROFILE = REPO / "config" / "fastdds.xml"
PARTICIPANT = "import rclpy; rclpy.init(); rclpy.create_node('profile_probe').destroy_node(); rclpy.shutdown()"


def test_every_process_scripts_iauv_starts_uses_the_profile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FASTRTPS_DEFAULT_PROFILES_FILE", raising=False)
    assert runtime_env()["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(PROFILE)


def test_fast_dds_parses_the_profile_without_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FASTRTPS_DEFAULT_PROFILES_FILE", raising=False)
    result = subprocess.run(
        [sys.executable, "-c", PARTICIPANT], env=runtime_env(), capture_output=True, text=True, timeout=60
    )
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert "XMLPARSER" not in output, output
