"""bag_read on bags cut and damaged at known places: what survives is exactly the complete chunks."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from mcap.reader import make_reader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from iauv_tools.bags.read import BagError, bag_files, iter_messages, summarise

CHUNKS, PER_CHUNK = 8, 50


@pytest.fixture(scope="module")
def complete_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    store = get_typestore(Stores.ROS2_JAZZY)
    String = store.types["std_msgs/msg/String"]
    path = tmp_path_factory.mktemp("bag") / "bag"
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection("/text", "std_msgs/msg/String", typestore=store)
        for k in range(CHUNKS * PER_CHUNK):
            writer.write(connection, 10**9 + k * 10**7, store.serialize_cdr(String(data=f"m{k}"), String.__msgtype__))
            if (k + 1) % PER_CHUNK == 0:
                writer.storage.close_chunk()
    return path


def chunk_spans(bag: Path) -> list[tuple[int, int]]:
    with next(bag.glob("*.mcap")).open("rb") as stream:
        indexes = make_reader(stream).get_summary().chunk_indexes
    return [(c.chunk_start_offset, c.chunk_start_offset + c.chunk_length) for c in indexes]


def damaged_copy(bag: Path, tmp_path: Path, cut: int | None = None, flip: int | None = None) -> Path:
    copy = tmp_path / "copy"
    shutil.copytree(bag, copy)
    mcap = next(copy.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    if flip is not None:
        data[flip] ^= 0xFF
    mcap.write_bytes(bytes(data[:cut] if cut is not None else data))
    return copy


def texts(bag: Path) -> list[str]:
    return [m.data[8:-1].decode() for m in iter_messages(bag)]


def test_a_complete_bag_is_summarised_from_its_footer(complete_bag: Path) -> None:
    summary = summarise(complete_bag)
    assert summary.from_footer and summary.problem is None
    assert summary.topics["/text"].count == CHUNKS * PER_CHUNK
    assert summary.topics["/text"].msgtype == "std_msgs/msg/String"
    assert summary.duration_s == pytest.approx((CHUNKS * PER_CHUNK - 1) * 0.01)
    assert texts(complete_bag) == [f"m{k}" for k in range(CHUNKS * PER_CHUNK)]


@pytest.mark.parametrize("chunk", range(1, CHUNKS))
def test_a_bag_cut_after_a_chunk_keeps_every_chunk_before_the_cut(
    complete_bag: Path, tmp_path: Path, chunk: int
) -> None:
    end = chunk_spans(complete_bag)[chunk - 1][1]
    copy = damaged_copy(complete_bag, tmp_path, cut=end)
    summary = summarise(copy)
    assert not summary.from_footer and summary.problem is None
    assert summary.topics["/text"].count == chunk * PER_CHUNK
    assert texts(copy) == [f"m{k}" for k in range(chunk * PER_CHUNK)]


@pytest.mark.parametrize("fraction", [0.01, 0.5, 0.99])
def test_a_bag_cut_inside_a_chunk_keeps_the_chunks_before_and_names_the_damage(
    complete_bag: Path,
    tmp_path: Path,
    fraction: float,
) -> None:
    start, end = chunk_spans(complete_bag)[3]
    copy = damaged_copy(complete_bag, tmp_path, cut=start + max(1, int(fraction * (end - start))))
    summary = summarise(copy)
    assert summary.topics["/text"].count == 3 * PER_CHUNK
    assert "ends inside a record" in summary.problem and "3 complete chunks" in summary.problem


def test_a_corrupted_chunk_stops_the_reading_there(complete_bag: Path, tmp_path: Path) -> None:
    """The record structure is checked (here the chunk's length field is broken). rosbags writes chunk
    CRCs as 0, "not computed" in MCAP, so a damaged payload byte that leaves the structure intact would
    pass unseen; CRCs are checked when a file has them."""
    start, _ = chunk_spans(complete_bag)[5]
    copy = damaged_copy(complete_bag, tmp_path, flip=start + 8)
    problems: list[str] = []
    messages = list(iter_messages(copy, problems=problems))
    assert len(messages) == 5 * PER_CHUNK
    assert problems and "corrupted" in problems[0]


def test_a_file_without_a_whole_header_is_not_a_bag(complete_bag: Path, tmp_path: Path) -> None:
    copy = damaged_copy(complete_bag, tmp_path, cut=12)
    with pytest.raises(BagError, match="header"):
        summarise(copy)


def test_metadata_naming_another_storage_is_refused(tmp_path: Path) -> None:
    (tmp_path / "metadata.yaml").write_text("rosbag2_bagfile_information: {storage_identifier: sqlite3}\n")
    with pytest.raises(BagError, match="sqlite3"):
        bag_files(tmp_path)
