"""Every process scripts/iauv starts uses the Fast DDS profile config/fastdds.xml (shared memory with big
segments, UDP on loopback only, discovery announcements that let processes started seconds apart find
each other at once, writers that send heartbeats often and suppress NACKs briefly), and Fast DDS accepts
it: a profile it cannot parse is only logged (on standard output), and the process goes on with Fast
DDS's defaults."""

from __future__ import annotations

import subprocess
import sys
from xml.etree import ElementTree

import pytest
from iauv_common.ros.spinning import FLUSH_TIMEOUT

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


NAMESPACE = {"p": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def writer_time(name: str) -> float:
    """A duration [s] of the default writer profile's times."""
    writers = [
        w
        for w in ElementTree.parse(PROFILE).getroot().findall("p:data_writer", NAMESPACE)
        if w.get("is_default_profile") == "true"
    ]
    assert len(writers) == 1
    duration = writers[0].find(f"p:times/p:{name}", NAMESPACE)
    assert duration is not None, name
    return int(duration.findtext("p:sec", "0", NAMESPACE)) + int(duration.findtext("p:nanosec", "0", NAMESPACE)) * 1e-9


def test_writers_send_a_heartbeat_often_enough_for_a_flush_to_end_well_within_its_timeout() -> None:
    """A reliable writer knows its readers have a sample only from their answers to its heartbeats; with
    Fast DDS's default period (3 s) a flush at shutdown (iauv_common.ros.spinning.flush_publishers) waited
    for the next one, up to FLUSH_TIMEOUT. The default writer profile must set the period, well below it."""
    assert 0.0 < writer_time("heartbeatPeriod") <= FLUSH_TIMEOUT / 10


def test_a_nack_at_the_next_heartbeat_is_answered() -> None:
    """The NACK suppression that saves the event thread a wake per sample and reader ignores a reader's
    NACK of a sample sent within it; shorter than the heartbeat period, the reader's NACK at the next
    heartbeat is answered, so a missed sample is sent again within two periods."""
    assert 0.0 < writer_time("nackSupressionDuration") < writer_time("heartbeatPeriod")
