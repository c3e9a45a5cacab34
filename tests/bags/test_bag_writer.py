"""The recorder's bag writer (iauv_tools.bags.writer): rosbag2 v9 MCAP bags that rosbags and our reader
read, readable up to the last flush when the writer never closes (a killed recorder)."""

from __future__ import annotations

import ctypes
import mmap
import os
import resource
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml
from iauv_common.message_definitions import stack_typestore
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
from rosbags.highlevel import AnyReader

from iauv_tools.bags import writer as writer_module
from iauv_tools.bags.direct_file import DirectFile, open_direct
from iauv_tools.bags.read import iter_messages, summarise
from iauv_tools.bags.writer import CHUNK_SIZE, RELEASE_BYTES, BagWriter, NoRoomError

ZERO = {"sec": 0, "nsec": 0}
QOS = [
    {
        "history": "keep_last",
        "depth": 10,
        "reliability": "reliable",
        "durability": "volatile",
        "deadline": ZERO,
        "lifespan": ZERO,
        "liveliness": "automatic",
        "liveliness_lease_duration": ZERO,
        "avoid_ros_namespace_conventions": False,
    }
]


def strings(count: int) -> list[bytes]:
    store = stack_typestore()
    String = store.types["std_msgs/msg/String"]
    return [store.serialize_cdr(String(data=f"m{k}"), String.__msgtype__) for k in range(count)]


def test_a_closed_bag_reads_back_with_rosbags_and_our_reader(tmp_path: Path) -> None:
    writer = BagWriter(tmp_path / "bag")
    channel = writer.add_topic("/text", "std_msgs/msg/String", QOS)
    for k, data in enumerate(strings(20)):
        writer.write(channel, 10**9 + k * 10**7, data)
    writer.close()
    assert sorted(p.name for p in (tmp_path / "bag").iterdir()) == ["bag_0.mcap", "metadata.yaml"]
    text = (tmp_path / "bag" / "metadata.yaml").read_text()
    assert "&" not in text and "*" not in text  # the QoS profiles' zero durations written out, as rosbag2 does
    metadata = yaml.safe_load(text)["rosbag2_bagfile_information"]
    assert metadata["version"] == 9 and metadata["message_count"] == 20
    assert metadata["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"] == QOS
    with AnyReader([tmp_path / "bag"], default_typestore=stack_typestore()) as reader:
        texts = [reader.deserialize(raw, c.msgtype).data for c, _, raw in reader.messages()]
    assert texts == [f"m{k}" for k in range(20)]
    summary = summarise(tmp_path / "bag")
    assert summary.from_footer and summary.topics["/text"].count == 20
    assert summary.duration_s == pytest.approx(0.19)


def test_metadata_yaml_is_what_yaml_text_writes_of_its_content(tmp_path: Path) -> None:
    """The writer writes each topic's lines once (writer.topic_entry_text) and the counts at each flush:
    the file must be exactly the whole document as yaml_text writes it, with no topic and with several."""
    writer = BagWriter(tmp_path / "bag")
    path = tmp_path / "bag" / "metadata.yaml"

    def written() -> dict:
        text = path.read_text()
        content = yaml.safe_load(text)
        assert text == writer_module.yaml_text(content)
        return content["rosbag2_bagfile_information"]

    writer.flush()
    assert written()["topics_with_message_count"] == []
    two_profiles = [QOS[0], {**QOS[0], "depth": 1, "reliability": "best_effort"}]
    text_channel = writer.add_topic("/text", "std_msgs/msg/String", two_profiles)
    other_channel = writer.add_topic("/other", "std_msgs/msg/String", QOS)
    data = strings(5)
    for k in range(3):
        writer.write(text_channel, 10**9 + k, data[k])
    writer.flush()
    topics = written()["topics_with_message_count"]
    assert [(t["topic_metadata"]["name"], t["message_count"]) for t in topics] == [("/text", 3), ("/other", 0)]
    assert topics[0]["topic_metadata"]["offered_qos_profiles"] == two_profiles
    assert topics[1]["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    writer.write(other_channel, 2 * 10**9, data[3])
    writer.close()
    metadata = written()
    assert [t["message_count"] for t in metadata["topics_with_message_count"]] == [3, 1]
    assert metadata["message_count"] == 4


def test_a_bag_never_closed_keeps_every_flushed_message(tmp_path: Path, bag_file: str) -> None:
    writer = BagWriter(tmp_path / "bag", chunk_size=1 << 30)
    channel = writer.add_topic("/text", "std_msgs/msg/String", QOS)
    data = strings(30)
    for k in range(20):
        writer.write(channel, 10**9 + k * 10**7, data[k])
    writer.flush()
    for k in range(20, 30):
        writer.write(channel, 10**9 + k * 10**7, data[k])  # lost with the process
    writer.stream.flush()
    summary = summarise(tmp_path / "bag")
    assert not summary.from_footer and summary.topics["/text"].count == 20
    assert len(list(iter_messages(tmp_path / "bag", {"/text"}))) == 20


def resident_pages(path: Path) -> list[bool]:
    """Which pages of the file are in the page cache (mincore(2) on a shared read-only mapping)."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.mmap.restype = ctypes.c_void_p
    libc.mmap.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_long]
    libc.munmap.argtypes = [ctypes.c_void_p, ctypes.c_size_t]
    libc.mincore.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p]
    size = path.stat().st_size
    vector = ctypes.create_string_buffer(-(-size // mmap.PAGESIZE))
    with open(path, "rb") as stream:
        address = libc.mmap(None, size, mmap.PROT_READ, mmap.MAP_SHARED, stream.fileno(), 0)
        assert address not in (None, ctypes.c_void_p(-1).value), os.strerror(ctypes.get_errno())
        try:
            assert libc.mincore(address, size, vector) == 0, os.strerror(ctypes.get_errno())
        finally:
            libc.munmap(address, size)
    return [bool(page & 1) for page in vector.raw]


def file_system_type(path: Path) -> str:
    """The type of the file system that holds `path` (the deepest mount point above it, /proc/self/mounts)."""
    mounts = [line.split()[1:3] for line in Path("/proc/self/mounts").read_text().splitlines()]
    above = [(point, kind) for point, kind in mounts if path.resolve().is_relative_to(point)]
    return max(above, key=lambda mount: len(mount[0]))[1]


@pytest.fixture(params=["direct", "buffered"])
def bag_file(request: pytest.FixtureRequest, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    """The bag's .mcap file written past the page cache (O_DIRECT), or buffered as on a file system
    that refuses O_DIRECT."""
    if request.param == "buffered":
        monkeypatch.setattr(writer_module, "open_direct", lambda path: None)
    else:
        probe = open_direct(tmp_path / "probe")
        if probe is None:
            pytest.skip(f"the file system of {tmp_path} ({file_system_type(tmp_path)}) refuses O_DIRECT")
        probe.close()
        (tmp_path / "probe").unlink()
    return request.param


def test_what_a_long_recording_wrote_leaves_the_page_cache_and_reads_back(tmp_path: Path, bag_file: str) -> None:
    if file_system_type(tmp_path) == "tmpfs":
        pytest.skip("a tmpfs file is its page cache")
    writer = BagWriter(tmp_path / "bag")
    assert isinstance(writer.stream, DirectFile) == (bag_file == "direct")
    channel = writer.add_topic("/image", "std_msgs/msg/String", QOS)
    big = bytes(300_000)
    count = 3 * RELEASE_BYTES // len(big)
    for k in range(count):
        writer.write(channel, k * 10**8, big)
    if bag_file == "buffered":
        out_of_cache = writer.released_bytes
        assert 2 * RELEASE_BYTES <= out_of_cache <= writer.stream.tell()
    else:
        writer.stream.flush()
        out_of_cache = writer.path.stat().st_size
        assert out_of_cache == writer.stream.tell() > 2 * RELEASE_BYTES
    assert not any(resident_pages(writer.path)[: out_of_cache // mmap.PAGESIZE])
    writer.close()
    assert [m.data for m in iter_messages(tmp_path / "bag", {"/image"})] == [big] * count


@contextmanager
def file_size_limit(size: int) -> Iterator[None]:
    """No file of this process grows past `size` bytes (EFBIG: Python ignores SIGXFSZ)."""
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (size, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))


def test_a_bag_with_no_room_left_is_cut_back_to_its_last_flush_and_reads(tmp_path: Path, bag_file: str) -> None:
    writer = BagWriter(tmp_path / "bag", chunk_size=1 << 30)
    channel = writer.add_topic("/text", "std_msgs/msg/String", QOS)
    data = strings(1)[0]
    written = flushed = 0
    with file_size_limit(64 * 1024), pytest.raises(NoRoomError) as raised:
        while True:
            writer.write(channel, 10**9 + written * 10**7, data)
            written += 1
            if written % 100 == 0:
                writer.flush()
                flushed = written
    assert 0 < flushed < written and raised.value.filename == str(writer.path)
    end = 13 + 29 + 8  # DataEnd, Footer, magic
    assert writer.path.stat().st_size == writer.flushed_bytes + end <= 64 * 1024 + end
    assert not writer.reserve.exists()
    metadata = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    summary = summarise(tmp_path / "bag")
    assert summary.problem is None and summary.topics["/text"].count == metadata["message_count"] == flushed
    with AnyReader([tmp_path / "bag"], default_typestore=stack_typestore()) as reader:
        assert sum(1 for _ in reader.messages()) == flushed
    writer.close()  # closed already: nothing more is written
    assert writer.path.stat().st_size == writer.flushed_bytes + end


def test_a_chunk_ends_once_it_holds_chunk_size_bytes(tmp_path: Path) -> None:
    """Camera-sized messages with small ones between them: every chunk but the last holds more than
    CHUNK_SIZE bytes and at most one message more (two images each here; the small messages after the
    last image make a chunk of their own), and no message is lost."""
    writer = BagWriter(tmp_path / "bag")
    image = writer.add_topic("/image", "std_msgs/msg/String", QOS)
    text = writer.add_topic("/text", "std_msgs/msg/String", QOS)
    small = strings(1)[0]
    big = bytes(921_615)
    for k in range(12):
        writer.write(image, k * 10**8, big)
        for j in range(50):
            writer.write(text, k * 10**8 + j, small)
    writer.close()
    with open(tmp_path / "bag" / "bag_0.mcap", "rb") as stream:
        chunks = [r for r in StreamReader(stream, emit_chunks=True).records if isinstance(r, Chunk)]
    sizes = [c.uncompressed_size for c in chunks]
    assert len(chunks) >= 6
    assert all(CHUNK_SIZE <= size <= CHUNK_SIZE + len(big) + 64 for size in sizes[:-1]), sizes
    assert summarise(tmp_path / "bag").topics["/text"].count == 12 * 50
