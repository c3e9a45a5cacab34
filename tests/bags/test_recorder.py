"""`scripts/iauv record`, `bag info` and `replay` as real processes, against a publisher with a known
output (tests/support/bag_source.py)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from iauv_common.message_definitions import stack_typestore
from mcap.reader import make_reader
from rclpy.duration import Duration
from rclpy.qos import LivelinessPolicy
from rosbags.highlevel import AnyReader

from iauv_tools.bags.read import iter_messages, summarise
from iauv_tools.bags.replay import recorded_qos
from iauv_tools.environment import REPO
from tests.support.bag_source import TICK, TOPICS, tick_of

pytestmark = pytest.mark.process

IAUV = str(REPO / "scripts" / "iauv")
PERIODIC = {topic: period for topic, (_, _, period) in TOPICS.items()}


def start_recorder(bag: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [IAUV, "record", "--all", "--use-sim-time", "-o", str(bag), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def start_source(duration: float, speed: float, progress: Path | None = None) -> subprocess.Popen:
    command = [sys.executable, "-m", "tests.support.bag_source", "--duration", str(duration), "--speed", str(speed)]
    if progress is not None:
        command += ["--progress", str(progress)]
    return subprocess.Popen(command, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stop(process: subprocess.Popen, sig: int = signal.SIGINT) -> str:
    process.send_signal(sig)
    output, _ = process.communicate(timeout=30)
    return output or ""


def recorded_stamps(bag: Path) -> dict[str, list[int]]:
    """Header stamps (in ticks) per source topic, read with rosbags' deserialiser."""
    store = stack_typestore()
    stamps: dict[str, list[int]] = {topic: [] for topic in PERIODIC}
    for message in iter_messages(bag, set(PERIODIC)):
        decoded = store.deserialize_cdr(message.data, message.msgtype)
        stamps[message.topic].append(tick_of(decoded.header.stamp.sec * 10**9 + decoded.header.stamp.nanosec))
    return stamps


def test_the_recorder_loads_type_supports_without_the_python_message_classes() -> None:
    """Each recorded type's C type support comes from its package's library: the recorder imports no
    message module of the types it records, so not numpy either (nor starts OpenBLAS's threads)."""
    probe = (
        "import sys\n"
        "from iauv_tools.bags.recorder import type_support\n"
        "for msgtype in ('sensor_msgs/msg/Imu', 'sensor_msgs/msg/Image', 'nav_msgs/msg/Odometry'):\n"
        "    type_support(msgtype)\n"
        "print(sorted(m for m in sys.modules if m.startswith(('sensor_msgs', 'nav_msgs', 'numpy'))))\n"
    )
    completed = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=True)
    assert completed.stdout.strip() == "[]"


@pytest.fixture(scope="module")
def long_recording(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, int], str]:
    """60 s of sim time with camera images (at twice the wall clock's pace: 30 s of recording)."""
    bag = tmp_path_factory.mktemp("long") / "bag"
    recorder = start_recorder(bag)
    source = start_source(duration=60.0, speed=2.0)
    output, errors = source.communicate(timeout=300)
    assert source.returncode == 0, errors
    time.sleep(1.0)
    log = stop(recorder)
    assert recorder.returncode == 0, log
    return bag, json.loads(output.strip().splitlines()[-1]), log


def test_every_published_message_is_in_the_bag(long_recording: tuple[Path, dict[str, int], str]) -> None:
    bag, published, _ = long_recording
    summary = summarise(bag)
    assert summary.from_footer and summary.problem is None
    recorded = {name: topic.count for name, topic in summary.topics.items() if name in published}
    assert recorded == published
    assert published["/src/camera/image_raw"] == 600 and published["/src/imu/data"] == 6000


def test_the_bag_is_rosbag2_version_9_mcap_with_our_schemas(long_recording: tuple[Path, dict[str, int], str]) -> None:
    bag, _, _ = long_recording
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert {t["topic_metadata"]["serialization_format"] for t in info["topics_with_message_count"]} == {"cdr"}
    qos = {
        t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"][0]
        for t in info["topics_with_message_count"]
    }
    assert qos["/src/camera/image_raw"]["reliability"] == "best_effort"
    assert qos["/src/robot_description"]["durability"] == "transient_local"
    # durations as offered: the lease of a publisher that offers one, the rmw's infinite otherwise
    assert qos["/src/mission/phase"]["liveliness"] == "automatic"
    assert qos["/src/mission/phase"]["liveliness_lease_duration"] == {"sec": 2, "nsec": 0}
    assert qos["/src/imu/data"]["deadline"] == {"sec": 9223372036, "nsec": 854775807}
    leased = recorded_qos(yaml.safe_dump([qos["/src/mission/phase"]]))
    assert leased.liveliness == LivelinessPolicy.AUTOMATIC and leased.liveliness_lease_duration == Duration(seconds=2)
    assert recorded_qos(yaml.safe_dump([qos["/src/imu/data"]])).liveliness_lease_duration == Duration()
    with (bag / info["relative_file_paths"][0]).open("rb") as stream:
        schemas = {s.name: s for s in make_reader(stream).get_summary().schemas.values()}
    phase = schemas["iauv_msgs/msg/MissionPhase"]
    assert phase.encoding == "ros2msg" and b"string reason" in phase.data and b"MSG: std_msgs/Header" in phase.data


def test_every_message_deserialises_with_anyreader_and_with_the_mcap_reader(
    long_recording: tuple[Path, dict[str, int], str],
) -> None:
    bag, published, _ = long_recording
    with AnyReader([bag], default_typestore=stack_typestore()) as reader:
        counted = 0
        for connection, _, raw in reader.messages():
            reader.deserialize(raw, connection.msgtype)
            counted += 1
    assert counted == sum(published.values())
    store = stack_typestore()
    counted = 0
    with next(bag.glob("*.mcap")).open("rb") as stream:
        for schema, _, message in make_reader(stream).iter_messages():
            store.deserialize_cdr(message.data, schema.name)
            counted += 1
    assert counted == sum(published.values())


def test_log_time_is_sim_time(long_recording: tuple[Path, dict[str, int], str]) -> None:
    """Log time = the recorder's sim clock when the message reached it: never more than one tick
    before the stamp (the stamp's own /clock sample may be handled just after the message), never past
    the sim time the source reached (the wall clock would be some 1.7e9 s), and it never runs back.
    How far it lags the stamp depends on the machine's load, so no bound is put on that."""
    bag, _, _ = long_recording
    store = stack_typestore()
    stamps, log_times = [], []
    for message in iter_messages(bag, {"/src/imu/data"}):
        stamp = store.deserialize_cdr(message.data, message.msgtype).header.stamp
        stamps.append(stamp.sec * 10**9 + stamp.nanosec)
        log_times.append(message.log_time_ns)
    assert min(t - s for t, s in zip(log_times, stamps, strict=True)) >= -TICK * 1e9
    assert max(log_times) <= max(stamps) + TICK * 1e9
    assert all(a <= b for a, b in zip(log_times, log_times[1:], strict=False))


def test_after_sigkill_everything_before_the_last_chunk_is_readable(tmp_path: Path) -> None:
    bag, progress = tmp_path / "bag", tmp_path / "progress"
    recorder = start_recorder(bag, "--chunk-seconds", "0.5")
    source = start_source(duration=12.0, speed=1.0, progress=progress)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not progress.exists() or float(progress.read_text() or 0) < 6.0):
        time.sleep(0.05)
    killed_at = float(progress.read_text())
    os.kill(recorder.pid, signal.SIGKILL)  # scripts/iauv execs the recorder: same process
    recorder.wait(10)
    source.communicate(timeout=60)
    stamps = recorded_stamps(bag)
    for topic, period in PERIODIC.items():
        ticks = stamps[topic]
        first = ticks[0]
        assert ticks == list(range(first, first + period * len(ticks), period)), f"{topic}: a gap"
        assert first <= period, f"{topic}: the beginning is missing"
        # at most about one second at risk: the chunk being filled (0.5 s) plus scheduling slack
        assert ticks[-1] * TICK >= killed_at - 1.0, f"{topic}: {killed_at - ticks[-1] * TICK:.2f} s lost"
    info = subprocess.run([IAUV, "bag", "info", str(bag)], capture_output=True, text=True, timeout=60)
    # 0 when the kill fell between two writes (nearly always), 1 with the damage named when it cut one
    assert info.returncode == 0 or "ends inside a record" in info.stderr, info.stderr
    assert "rebuilt by scanning" in info.stdout
    imu_line = next(line for line in info.stdout.splitlines() if "/src/imu/data" in line)
    assert f" {len(stamps['/src/imu/data'])} msgs" in imu_line


def test_sigterm_closes_the_bag_properly(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    recorder = start_recorder(bag)
    source = start_source(duration=3.0, speed=1.0)
    output, _ = source.communicate(timeout=60)
    log = stop(recorder, signal.SIGTERM)
    assert recorder.returncode == 0, log
    summary = summarise(bag)
    assert summary.from_footer
    published = json.loads(output.strip().splitlines()[-1])
    assert {k: summary.topics[k].count for k in published} == published


@pytest.mark.parametrize("make", ["missing", "empty", "not-mcap", "truncated-header"])
def test_bag_info_and_replay_reject_what_is_not_a_bag(tmp_path: Path, make: str) -> None:
    target = tmp_path / "bag"
    if make != "missing":
        target.mkdir()
    if make == "not-mcap":
        (target / "bag.mcap").write_text("hello")
        (target / "metadata.yaml").write_text("rosbag2_bagfile_information: {storage_identifier: mcap}\n")
    if make == "truncated-header":
        (target / "bag.mcap").write_bytes(b"\x89MCAP0\r\n\x01\x05")
    for command in (["bag", "info"], ["replay"]):
        result = subprocess.run([IAUV, *command, str(target)], capture_output=True, text=True, timeout=60)
        assert result.returncode == 1, (command, result.stdout, result.stderr)
        assert "Traceback" not in result.stderr and str(target) in result.stderr


def test_replay_publishes_every_message_with_its_recorded_spacing(
    long_recording: tuple[Path, dict[str, int], str],
    tmp_path: Path,
) -> None:
    """Replay ten seconds' worth (--rate 6 of the 60 s bag), re-record it, compare. The replay waits for
    its subscriber (--wait-for-subscribers): it is started first and says so, then the recorder."""
    bag, published, _ = long_recording
    again = tmp_path / "again"
    replay = subprocess.Popen(
        [
            IAUV,
            "replay",
            str(bag),
            "--rate",
            "6",
            "--wait-for-subscribers",
            "--topics",
            "/src/imu/data",
            "/src/camera/image_raw",
            "/src/mission/phase",
            "/src/robot_description",
            "--remap",
            "/src/mission/phase:=/replayed/phase",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    # nothing else goes to stderr first (rcl took --remap's FROM:=TO for a rule of its own once, and warned)
    assert replay.stderr.readline().startswith("scripts/iauv replay: waiting for a subscriber on /replayed/phase")
    recorder = subprocess.Popen(
        [
            IAUV,
            "record",
            "-o",
            str(again),
            "/src/imu/data",
            "/src/camera/image_raw",
            "/replayed/phase",
            "/src/robot_description",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    _, stderr = replay.communicate(timeout=180)
    assert replay.returncode == 0, stderr
    time.sleep(1.0)
    stop(recorder)
    summary = summarise(again)
    counts = {name: topic.count for name, topic in summary.topics.items()}
    assert counts.get("/replayed/phase") == published["/src/mission/phase"]
    assert counts.get("/src/robot_description") == 1
    # A best-effort topic (the IMU's) loses what a loaded recorder cannot take at 600 msg/s; a reliable
    # one loses nothing.
    assert counts.get("/src/imu/data", 0) > 0
    # The recorded spacing holds: at full speed the 6000 IMU messages would take well under a second;
    # on a loaded machine the replay falls behind its schedule (it says by how much), never ahead.
    assert summary.duration_s >= 0.95 * 60.0 / 6
    assert "lag behind schedule" in stderr
