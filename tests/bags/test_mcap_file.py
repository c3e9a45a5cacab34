"""An MCAP file written a built chunk at a time (iauv_tools.bags.mcap_file): mcap's own readers read
it through its summary (chunk indexes, statistics, CRCs checked) and by scanning it, and each message
index points at its channel's messages in its chunk."""

from __future__ import annotations

import io
import struct

from iauv_common.ros._serialized_recording import ChunkBuilder
from mcap.reader import NonSeekingReader, SeekingReader
from mcap.records import Chunk, ChunkIndex, MessageIndex
from mcap.stream_reader import StreamReader

from iauv_tools.bags.mcap_file import BuiltChunk, McapFile


def written(chunk_size: int = 256) -> tuple[bytes, list[tuple[str, int, bytes]]]:
    """A file of two channels over several chunks, and (topic, log time, data) of what it holds."""
    stream = io.BytesIO()
    mcap = McapFile(stream, profile="ros2", library="test")
    schema = mcap.add_schema("std_msgs/msg/String", "ros2msg", b"string data")
    channels = {topic: mcap.add_channel(topic, "cdr", schema, {"offered_qos_profiles": ""}) for topic in ("/a", "/b")}
    builder = ChunkBuilder(chunk_size)
    messages = []
    for k in range(40):
        topic = "/a" if k % 3 else "/b"
        data = f"message {k}".encode() * (1 + k % 4)
        messages.append((topic, 1000 + 10 * k, data))
        if builder.add(channels[topic], 1000 + 10 * k, data):
            mcap.add_chunk(BuiltChunk.taken(builder.take()))
    mcap.add_chunk(BuiltChunk.taken(builder.take()))
    mcap.finish()
    return stream.getvalue(), messages


def test_the_file_reads_through_its_summary_with_its_crcs_checked() -> None:
    data, messages = written()
    reader = SeekingReader(io.BytesIO(data), validate_crcs=True)
    read = [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages(log_time_order=False)]
    assert read == messages
    summary = reader.get_summary()
    assert summary is not None and summary.statistics is not None
    statistics = summary.statistics
    assert statistics.message_count == 40 and statistics.chunk_count == len(summary.chunk_indexes) > 3
    assert (statistics.message_start_time, statistics.message_end_time) == (1000, 1390)
    by_topic = {c.topic: statistics.channel_message_counts[i] for i, c in summary.channels.items()}
    assert by_topic == {"/a": 26, "/b": 14}
    assert [s.name for s in summary.schemas.values()] == ["std_msgs/msg/String"]
    assert reader.get_header().profile == "ros2"


def test_the_file_reads_when_scanned_as_a_killed_writer_leaves_it() -> None:
    data, messages = written()
    read = [(c.topic, m.log_time, m.data) for _, c, m in NonSeekingReader(io.BytesIO(data)).iter_messages()]
    assert read == messages


def test_every_message_index_points_at_its_channels_messages_in_its_chunk() -> None:
    data, _ = written()
    records = list(StreamReader(io.BytesIO(data), emit_chunks=True).records)
    summary = SeekingReader(io.BytesIO(data)).get_summary()
    assert summary is not None
    for chunk_index in summary.chunk_indexes:
        assert isinstance(chunk_index, ChunkIndex)
        at_chunk = io.BytesIO(data[chunk_index.chunk_start_offset :])
        chunk = next(StreamReader(at_chunk, skip_magic=True, emit_chunks=True).records)
        # opcode and length, start and end time, uncompressed size and CRC, compression "", records' length
        assert isinstance(chunk, Chunk) and chunk_index.chunk_length == 9 + 8 + 8 + 8 + 4 + 4 + 8 + len(chunk.data)
        for channel, offset in chunk_index.message_index_offsets.items():
            index = next(StreamReader(io.BytesIO(data[offset:]), skip_magic=True).records)
            assert isinstance(index, MessageIndex) and index.channel_id == channel
            for log_time, at in index.records:
                opcode, _, channel_id, _, message_log_time = struct.unpack_from("<BQHIQ", chunk.data, at)
                assert (opcode, channel_id, message_log_time) == (0x05, channel, log_time)
    assert sum(isinstance(r, Chunk) for r in records) == len(summary.chunk_indexes)
