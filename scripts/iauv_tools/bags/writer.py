"""Writing rosbag2 bags: a folder with metadata.yaml (rosbag2 version 9) and one MCAP file (profile
ros2, CDR messages, ros2msg schemas with the full definitions, chunk and summary CRCs), from serialized
messages. No rclpy: the recorder, the bag benchmark and the tests share it. The MCAP file is written a
chunk at a time (bags.mcap_file); the chunks come built from the recorder's data path (`add_chunk`)
or are built here a message at a time (`write`). The file is written past the page cache where the
file system allows it (bags.direct_file), else buffered with its pages released (`release_written`).

Crash safety: `flush` closes the chunk in progress, writes it to the file and rewrites metadata.yaml,
so that after a kill everything before the last flush is readable (`scripts/iauv bag info` rebuilds
the summary a killed writer could not write). When the file system has no room left (a full disk, a
quota, a file size limit), the writer cuts the file back to the end of its last complete flush, which
metadata.yaml describes, ends it there with a footer without summary (valid MCAP: readers scan it,
rosbags included), in room it set aside when it opened the bag, and raises `NoRoomError`.
"""

from __future__ import annotations

import contextlib
import errno
import mmap
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, BinaryIO

import yaml
from iauv_common.atomic_files import write_text_atomically
from iauv_common.message_definitions import ros2msg_definition, stack_typestore
from iauv_common.ros._serialized_recording import ChunkBuilder
from mcap.data_stream import RecordBuilder
from mcap.records import DataEnd, Footer
from mcap.writer import MCAP0_MAGIC

from iauv_tools.bags.direct_file import DirectFile, open_direct
from iauv_tools.bags.mcap_file import BuiltChunk, McapFile

QosDict = dict[str, Any]
# The errors of a file system that cannot hold more: full, over quota, over the process's file size limit.
NO_ROOM_ERRORS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG})
END_RESERVE_BYTES = 64 * 1024  # set aside for the end of a bag cut short (the end itself takes 50 bytes)
# A chunk is finished once it holds more than this (mcap.Writer's own default; the chunk ends with the
# first message that takes it past the size, so a 1 MiB chunk holds up to two camera images). When
# chunks were built by mcap.Writer, in one growing buffer copied twice more to finish it, larger chunks
# cost more per MB: camera-sized messages (921 kB) with 200 small ones between them took 1.7-2.6 ms/MB
# of CPU at 1 MiB and 3.6-4.9 ms/MB at 4 MiB.
CHUNK_SIZE = 1024 * 1024
# Once a buffered file (one that is not a DirectFile) holds this much more than it has given back, it
# is written to disk and its pages leave the page cache (`release_written`): a long recording does not
# fill the page cache, and the pages it writes next are the ones it just gave back. Fresh ones cost
# much more where a VM hands free memory back to its host (free page reporting), which then supplies
# each page anew on its first touch: writing 200 MiB cost 2.1-3.3 ms/MB of system CPU into fresh page
# cache and 0.30-0.40 ms/MB given back every 8 MiB (docs/architecture.md, "The recorder's data path").
RELEASE_BYTES = 8 * 1024 * 1024


class NoRoomError(OSError):
    """The bag could not grow; it was cut back to its last complete flush."""


class BlockDumper(yaml.CSafeDumper):
    """PyYAML's safe dumper with libyaml's C emitter (the metadata is rewritten at every flush), writing
    a mapping used twice out twice, as rosbag2 does, instead of as an anchor and an alias."""

    def ignore_aliases(self, data: object) -> bool:
        return True


def yaml_text(data: object) -> str:
    """Block-style YAML without anchors."""
    return yaml.dump(data, Dumper=BlockDumper, default_flow_style=False, sort_keys=False)


TOPICS_KEY = "topics_with_message_count"


def topic_entry_text(topic_metadata: dict[str, Any]) -> str:
    """The lines of one item of metadata.yaml's topics_with_message_count before its message_count, as
    yaml_text writes them in the whole document (two levels in). PyYAML's representer is Python: a
    mission's 37 topics with their QoS profiles took 4.4 ms to write at every flush (twice a second), so
    each topic's lines are written once and a flush writes the rest, 0.6 ms with the file's atomic
    replacement (tests/bags/test_bag_writer.py checks the file against yaml_text of its content)."""
    item = yaml_text([{"topic_metadata": topic_metadata}])
    return "".join("  " + line for line in item.splitlines(keepends=True))


class BagWriter:
    def __init__(self, folder: Path, chunk_size: int = CHUNK_SIZE) -> None:
        """Create the bag folder (it must not exist) and its .mcap file."""
        folder.mkdir(parents=True)
        self.folder = folder
        self.path = folder / f"{folder.name}_0.mcap"
        self.reserve = folder / ".end-reserve"
        self.reserve.write_bytes(bytes(END_RESERVE_BYTES))
        # Past the page cache where the file system allows it; else buffered, its pages released.
        self.stream: DirectFile | BinaryIO = open_direct(self.path) or open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self.chunk_size = chunk_size
        self.file = McapFile(self.stream, profile="ros2", library="iauv_tools")
        self.chunk = ChunkBuilder(chunk_size)  # the messages given to `write`
        self.stream.flush()
        self.flushed_bytes = self.stream.tell()  # the file's length at the end of the last complete flush
        self.released_bytes = 0  # the file's pages before this offset are on disk and out of the page cache
        self.schemas: dict[str, int] = {}
        self.hashes: dict[str, str] = {}
        self.topic_entries: dict[int, str] = {}  # each channel's lines in metadata.yaml (topic_entry_text)
        self.counts: dict[int, int] = {}
        self.start_ns: int | None = None
        self.end_ns = 0
        self.closed = False

    def add_topic(self, topic: str, msgtype: str, offered_qos: list[QosDict]) -> int:
        """A channel for `topic` of type `msgtype` (as sensor_msgs/msg/Image) with its publishers'
        offered QoS profiles (rosbag2 v9 form); returns its id."""
        with self.room():
            if msgtype not in self.schemas:
                self.schemas[msgtype] = self.file.add_schema(
                    name=msgtype, encoding="ros2msg", data=ros2msg_definition(msgtype).encode()
                )
                self.hashes[msgtype] = stack_typestore().hash_rihs01(msgtype)
            channel = self.file.add_channel(
                topic=topic,
                message_encoding="cdr",
                schema_id=self.schemas[msgtype],
                metadata={"offered_qos_profiles": yaml_text(offered_qos)},
            )
        self.topic_entries[channel] = topic_entry_text(
            {
                "name": topic,
                "type": msgtype,
                "serialization_format": "cdr",
                "offered_qos_profiles": offered_qos,
                "type_description_hash": self.hashes[msgtype],
            }
        )
        self.counts[channel] = 0
        return channel

    def write(self, channel: int, log_time: int, data: bytes) -> None:
        """Add one message (log time [ns], its serialized bytes) to the chunk in progress; a chunk that
        holds more than the chunk size is written."""
        if self.chunk.add(channel, log_time, data):
            self.write_chunk_in_progress()

    def add_chunk(self, chunk: BuiltChunk) -> None:
        """Write a finished chunk of the channels of this bag (counted in metadata.yaml at the next flush)."""
        with self.room():
            self.file.add_chunk(chunk)
            self.release_written()
        for channel, count in chunk.counts.items():
            self.counts[channel] += count
        start = chunk.message_start_time
        self.start_ns = start if self.start_ns is None else min(self.start_ns, start)
        self.end_ns = max(self.end_ns, chunk.message_end_time)

    def release_written(self) -> None:
        """Once RELEASE_BYTES or more have been written since the last release, write the file to disk
        and drop its whole pages up to the end from the page cache (the bag stays as it is; reading
        it again reads it from disk). A DirectFile has no pages there."""
        if isinstance(self.stream, DirectFile):
            return
        end = self.stream.tell()
        end -= end % mmap.PAGESIZE
        if end - self.released_bytes < RELEASE_BYTES:
            return
        self.stream.flush()
        descriptor = self.stream.fileno()
        os.fdatasync(descriptor)
        os.posix_fadvise(descriptor, self.released_bytes, end - self.released_bytes, os.POSIX_FADV_DONTNEED)
        self.released_bytes = end

    def write_chunk_in_progress(self) -> None:
        """Write the chunk of the messages given to `write`, if it holds any."""
        taken = self.chunk.take()
        if taken is not None:
            self.add_chunk(BuiltChunk.taken(taken))

    def flush(self) -> None:
        """Close the chunk in progress, write it to the file and rewrite metadata.yaml."""
        self.write_chunk_in_progress()
        with self.room():
            self.stream.flush()
            self.write_metadata()
            self.flushed_bytes = self.stream.tell()

    def close(self) -> None:
        if self.closed:
            return
        self.write_chunk_in_progress()
        with self.room():
            self.file.finish()
            self.stream.close()
            self.write_metadata()
        self.closed = True
        self.reserve.unlink(missing_ok=True)

    @contextmanager
    def room(self) -> Iterator[None]:
        """Turn a file system with no room left into `NoRoomError`, after cutting the file back."""
        try:
            yield
        except OSError as error:
            if error.errno not in NO_ROOM_ERRORS:
                raise
            self.closed = True
            with contextlib.suppress(OSError):
                self.stream.close()  # the buffer still holds what did not fit: it is dropped with the file's tail
            self.end_cut_short()
            raise NoRoomError(error.errno, f"no room for the bag: {error.strerror}", str(self.path)) from error

    def end_cut_short(self) -> None:
        """Cut the file back to the last complete flush and end it: DataEnd (no CRC), a Footer that
        points at no summary, the magic (the MCAP specification's minimal end)."""
        os.truncate(self.path, self.flushed_bytes)
        self.reserve.unlink(missing_ok=True)
        end = RecordBuilder()
        DataEnd(data_section_crc=0).write(end)
        Footer(summary_start=0, summary_offset_start=0, summary_crc=0).write(end)
        with contextlib.suppress(OSError), open(self.path, "ab") as stream:
            stream.write(end.end() + MCAP0_MAGIC)

    def write_metadata(self) -> None:
        """metadata.yaml as rosbag2 writes it (version 9), replaced atomically."""
        count = sum(self.counts.values())
        start = self.start_ns or 0
        duration = self.end_ns - start if count else 0
        info = {
            "version": 9,
            "storage_identifier": "mcap",
            "relative_file_paths": [self.path.name],
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": count,
            TOPICS_KEY: [],  # written below, from each topic's lines
            "compression_format": "",
            "compression_mode": "",
            "files": [
                {
                    "path": self.path.name,
                    "starting_time": {"nanoseconds_since_epoch": start},
                    "duration": {"nanoseconds": duration},
                    "message_count": count,
                }
            ],
            "custom_data": None,
            "ros_distro": "jazzy",
        }
        text = yaml_text({"rosbag2_bagfile_information": info})
        if self.topic_entries:
            counts = self.counts
            entries = "".join(f"{lines}    message_count: {counts[c]}\n" for c, lines in self.topic_entries.items())
            text = text.replace(f"  {TOPICS_KEY}: []\n", f"  {TOPICS_KEY}:\n{entries}", 1)
        write_text_atomically(self.folder / "metadata.yaml", text)
