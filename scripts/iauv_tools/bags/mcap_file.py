"""An MCAP file written a finished chunk at a time (the MCAP specification, as mcap.Writer lays it
out): the magic and the header; schema and channel records in the data section, each before any
message of its channel; chunks (uncompressed, with their CRC) each followed by its message indexes;
at the end the data end, the summary (the schemas and channels again, the statistics, the chunk
indexes, the summary offsets) and the footer with the summary's CRC.

The chunks come built, by iauv_common.ros._serialized_recording: its ChunkRecorder (the recorder's
data path, which takes the messages without Python) or its ChunkBuilder (BagWriter.write). So the
per-message work is done once, in C++, and Python writes a chunk's bytes in two calls. The CRCs are
zlib's CRC-32 (the specification's), computed by zlib-ng: 0.02 ms/MB against zlib's 0.21.
"""

from __future__ import annotations

import struct
from collections import defaultdict
from dataclasses import dataclass
from typing import Protocol

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import Channel, ChunkIndex, DataEnd, Footer, Header, Schema, Statistics, SummaryOffset
from mcap.writer import MCAP0_MAGIC
from zlib_ng import zlib_ng

# A chunk record's fields up to its records: opcode, length, message start and end time, uncompressed
# size and CRC, the compression ("": u32 length 0), the records' length.
CHUNK_HEADER = struct.Struct("<BQQQQIIQ")
CHUNK_FIELDS_BYTES = CHUNK_HEADER.size - 9  # the record's length counts what follows opcode and length
MESSAGE_INDEX_HEADER = struct.Struct("<BQHI")  # opcode, length, channel id, the entries' length
MESSAGE_INDEX_FIELDS_BYTES = MESSAGE_INDEX_HEADER.size - 9


@dataclass(frozen=True)
class BuiltChunk:
    """A chunk's message records and what indexes them, as the ChunkBuilder returns them."""

    records: memoryview  # message records back to back (read-only, the builder's buffer)
    message_start_time: int  # [ns] smallest log time
    message_end_time: int  # [ns] largest log time
    message_indexes: dict[int, bytes]  # channel id -> (log time [ns], offset in records) u64 pairs
    counts: dict[int, int]  # channel id -> messages

    @classmethod
    def taken(cls, chunk: tuple[object, int, int, dict[int, bytes], dict[int, int]]) -> BuiltChunk:
        """A chunk as ChunkBuilder.take and ChunkRecorder.take_chunks return it."""
        records, start, end, indexes, counts = chunk
        return cls(memoryview(records), start, end, indexes, counts)


class AppendStream(Protocol):
    """What McapFile writes to: a binary file opened for writing (or bags.direct_file.DirectFile)."""

    def write(self, data: bytes | memoryview, /) -> int: ...

    def tell(self) -> int: ...


class McapFile:
    """Writes one MCAP file to `stream` (which it does not close)."""

    def __init__(self, stream: AppendStream, profile: str, library: str) -> None:
        self.stream = stream
        self.schemas: list[Schema] = []
        self.channels: list[Channel] = []
        self.chunk_indexes: list[ChunkIndex] = []
        self.statistics = Statistics(
            message_count=0,
            schema_count=0,
            channel_count=0,
            attachment_count=0,
            metadata_count=0,
            chunk_count=0,
            message_start_time=0,
            message_end_time=0,
            channel_message_counts=defaultdict(int),
        )
        self.stream.write(MCAP0_MAGIC)
        self.write_record(Header(profile=profile, library=library))

    def write_record(self, record: Header | Schema | Channel | DataEnd | Footer) -> None:
        builder = RecordBuilder()
        record.write(builder)
        self.stream.write(builder.end())

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self.schemas) + 1, name=name, encoding=encoding, data=data)
        self.write_record(schema)
        self.schemas.append(schema)
        self.statistics.schema_count += 1
        return schema.id

    def add_channel(self, topic: str, message_encoding: str, schema_id: int, metadata: dict[str, str]) -> int:
        channel = Channel(
            id=len(self.channels) + 1,
            topic=topic,
            message_encoding=message_encoding,
            schema_id=schema_id,
            metadata=metadata,
        )
        self.write_record(channel)
        self.channels.append(channel)
        self.statistics.channel_count += 1
        return channel.id

    def add_chunk(self, chunk: BuiltChunk) -> None:
        """The chunk record, then one message index per channel it holds."""
        size = chunk.records.nbytes
        start = self.stream.tell()
        self.stream.write(
            CHUNK_HEADER.pack(
                Opcode.CHUNK,
                CHUNK_FIELDS_BYTES + size,
                chunk.message_start_time,
                chunk.message_end_time,
                size,
                zlib_ng.crc32(chunk.records),
                0,
                size,
            )
        )
        self.stream.write(chunk.records)
        indexes_start = self.stream.tell()
        offsets: dict[int, int] = {}
        index_bytes = 0
        for channel, entries in chunk.message_indexes.items():
            offsets[channel] = indexes_start + index_bytes
            self.stream.write(
                MESSAGE_INDEX_HEADER.pack(
                    Opcode.MESSAGE_INDEX, MESSAGE_INDEX_FIELDS_BYTES + len(entries), channel, len(entries)
                )
            )
            self.stream.write(entries)
            index_bytes += MESSAGE_INDEX_HEADER.size + len(entries)
        self.chunk_indexes.append(
            ChunkIndex(
                message_start_time=chunk.message_start_time,
                message_end_time=chunk.message_end_time,
                chunk_start_offset=start,
                chunk_length=indexes_start - start,
                message_index_offsets=offsets,
                message_index_length=index_bytes,
                compression="",
                compressed_size=size,
                uncompressed_size=size,
            )
        )
        statistics = self.statistics
        if statistics.message_count == 0:
            statistics.message_start_time = chunk.message_start_time
        statistics.message_start_time = min(statistics.message_start_time, chunk.message_start_time)
        statistics.message_end_time = max(statistics.message_end_time, chunk.message_end_time)
        for channel, count in chunk.counts.items():
            statistics.channel_message_counts[channel] += count
            statistics.message_count += count
        statistics.chunk_count += 1

    def finish(self) -> None:
        """The data end, the summary and the footer (no data section CRC, as mcap.Writer by default)."""
        self.write_record(DataEnd(data_section_crc=0))
        summary_start = self.stream.tell()
        summary = RecordBuilder()
        offsets: list[SummaryOffset] = []
        groups = [
            (Opcode.SCHEMA, self.schemas),
            (Opcode.CHANNEL, self.channels),
            (Opcode.STATISTICS, [self.statistics]),
            (Opcode.CHUNK_INDEX, self.chunk_indexes),
        ]
        for opcode, records in groups:
            group_start = summary.count
            for record in records:
                record.write(summary)
            offsets.append(
                SummaryOffset(
                    group_opcode=opcode,
                    group_start=summary_start + group_start,
                    group_length=summary.count - group_start,
                )
            )
        summary_offset_start = summary_start + summary.count
        for offset in offsets:
            offset.write(summary)
        data = summary.end()
        footer_fields = struct.pack("<BQQQ", Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start)
        summary_crc = zlib_ng.crc32(footer_fields, zlib_ng.crc32(data))
        self.stream.write(data)
        self.write_record(
            Footer(summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=summary_crc)
        )
        self.stream.write(MCAP0_MAGIC)
