"""Bad input to `scripts/iauv mission`: one clear line per problem, naming the key path, before anything
starts (issue 17's finding 1: wrong types started the stack and hung it; misspelt keys were ignored)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from iauv_tools.environment import REPO

pytestmark = pytest.mark.process

IAUV = str(REPO / "scripts" / "iauv")


def mission(*arguments: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([IAUV, "mission", *arguments], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    "speed, message", [("-0.1", "must be in (0, 0.5]"), ("5", "must be in (0, 0.5]"), ("fast", "invalid float value")]
)
def test_a_bad_speed_is_refused(tmp_path: Path, speed: str, message: str) -> None:
    result = mission("--speed", speed, "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and message in result.stderr
    assert not (tmp_path / "out" / "logs").exists()


def test_a_missing_config_is_refused(tmp_path: Path) -> None:
    result = mission("--config", str(tmp_path / "nowhere.yaml"), "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and "no such file" in result.stderr


@pytest.mark.parametrize(
    "text, message",
    [
        ("parameters: [unclosed", "not valid YAML at line 1"),
        ("- a list", "expected a mapping"),
        ("bogus: 1", "bogus: unknown key; known: ideal_sensors, mission, parameters"),
        ("parameters: {simulatr: {}}", "parameters.simulatr: unknown key; did you mean simulator?"),
        ("mission: {wall_timout: 10.0}", "mission.wall_timout: unknown key; did you mean wall_timeout?"),
        ("mission: {wall_timeout: long}", "mission.wall_timeout: input should be a valid number, got 'long'"),
        (
            "parameters: {simulator: {scenario: {curent: [0.1, 0.0, 0.0]}}}",
            "parameters.simulator.scenario.curent: unknown key; did you mean current?",
        ),
        (
            "parameters: {simulator: {scenario: {current: fast}}}",
            "parameters.simulator.scenario.current: input should be a valid list, got 'fast'",
        ),
        (
            "parameters: {sequencer: {phases: {seen_frames: two}}}",
            "parameters.sequencer.phases.seen_frames: input should be a valid integer, got 'two'",
        ),
        (
            "parameters: {control: {gripper: {force_setpoint: 30.0}}}",
            "touch_force <= force_setpoint <= force_limit",
        ),
        (
            "parameters: {navigation: {datum_latitude: 10.0}}",
            "parameters.simulator.sensors.gps.datum_latitude (44.095) and parameters.navigation.datum_latitude (10.0)",
        ),
    ],
)
def test_a_malformed_config_is_refused(tmp_path: Path, text: str, message: str) -> None:
    config = tmp_path / "mission.yaml"
    config.write_text(text)
    result = mission("--config", str(config), "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out" / "logs").exists()


def test_an_unwritable_output_directory_is_refused(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = mission("--out", str(blocker / "sub"))
    assert result.returncode == 2 and "cannot write there" in result.stderr


def test_an_output_directory_holding_a_mission_is_refused(tmp_path: Path) -> None:
    (tmp_path / "bag").mkdir()
    result = mission("--out", str(tmp_path))
    assert result.returncode == 2 and "holds a mission already" in result.stderr


def test_a_live_port_in_use_or_out_of_range_is_refused_before_anything_starts(tmp_path: Path) -> None:
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = mission("--live", str(port), "--out", str(tmp_path / "out"))
        assert result.returncode == 2 and f"--live: port {port} on 127.0.0.1 is in use" in result.stderr
        assert not (tmp_path / "out" / "logs").exists()
        alone = subprocess.run([IAUV, "live", str(port)], capture_output=True, text=True, timeout=120)
        assert alone.returncode == 2 and f"port {port} on 127.0.0.1 is in use" in alone.stderr
    result = mission("--live", "70000", "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and "a port is a number in 1..65535, got 70000" in result.stderr
