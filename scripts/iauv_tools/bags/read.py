"""Reading rosbag2 MCAP folders, also those a killed recorder left without a summary.

A complete .mcap file ends with a summary section and a footer; `summarise` reads those. A file whose
recorder was killed ends after its last written chunk, possibly in the middle of one: then the file is
scanned record by record, every completed chunk counts, and the scan stops at the first incomplete or
corrupted record (CRCs are checked), saying where. No rclpy here: `bag info`, `replay` and the report
share this module, and it is tested on its own.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Footer, Message, Schema
from mcap.stream_reader import StreamReader, breakup_chunk

MAGIC = b"\x89MCAP0\r\n"
# A record whose length exceeds this is corrupt (the recorder's chunks are far smaller).
RECORD_SIZE_LIMIT = 1 << 30


class BagError(Exception):
    """A folder that is not a readable bag; the message says why, for the user."""


@dataclass
class TopicSummary:
    name: str
    msgtype: str
    count: int = 0
    offered_qos: str = ""


@dataclass
class BagSummary:
    folder: Path
    files: list[Path]
    topics: dict[str, TopicSummary]
    start_ns: int
    end_ns: int
    from_footer: bool
    problem: str | None = None  # why reading stopped early, if it did

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    @property
    def duration_s(self) -> float:
        return max(0, self.end_ns - self.start_ns) * 1e-9 if self.message_count else 0.0


@dataclass
class RecordedMessage:
    topic: str
    msgtype: str
    log_time_ns: int
    data: bytes
    offered_qos: str = field(default="", repr=False)


def bag_files(folder: Path) -> list[Path]:
    """The .mcap files of a bag folder, in the order metadata.yaml lists them (else by name)."""
    if not folder.exists():
        raise BagError(f"{folder}: no such file or directory")
    if folder.is_file():
        if folder.suffix == ".mcap":
            return [folder]
        raise BagError(f"{folder}: not a bag (a bag is a folder holding metadata.yaml and .mcap files)")
    info = bag_metadata(folder / "metadata.yaml")
    storage = info.get("storage_identifier", "mcap")
    if storage != "mcap":
        raise BagError(f"{folder}: storage '{storage}' is not supported, only mcap")
    files = [folder / str(name) for name in info.get("relative_file_paths") or []]
    if not files or not all(f.is_file() for f in files):
        files = sorted(folder.glob("*.mcap"))
    if not files:
        raise BagError(f"{folder}: not a bag (no .mcap file in it)")
    for path in files:
        with path.open("rb") as stream:
            if stream.read(len(MAGIC)) != MAGIC:
                raise BagError(f"{path}: not an MCAP file (bad magic bytes)")
    return files


def bag_metadata(path: Path) -> dict:
    """rosbag2_bagfile_information of metadata.yaml; {} when it is missing or unreadable (a killed
    recording may have none: the .mcap files then speak for themselves)."""
    try:
        info = yaml.load(path.read_text(), Loader=yaml.CSafeLoader)["rosbag2_bagfile_information"]
    except Exception:
        return {}
    return info if isinstance(info, dict) else {}


def has_footer(path: Path) -> bool:
    with path.open("rb") as stream:
        stream.seek(0, 2)
        if stream.tell() < 2 * len(MAGIC) + 29:
            return False
        stream.seek(-len(MAGIC), 2)
        return stream.read() == MAGIC


def channel_qos(channel: Channel) -> str:
    return channel.metadata.get("offered_qos_profiles", "")


class FileScan:
    """Every record of one .mcap file in file order, stopping cleanly at truncation or corruption."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.problem: str | None = None
        self.complete_chunks = 0

    def messages(self) -> Iterator[tuple[Channel, Message]]:
        """Raises BagError if not even the header record is whole."""
        size = self.path.stat().st_size
        with self.path.open("rb") as stream:
            reader = StreamReader(stream, emit_chunks=True, validate_crcs=True, record_size_limit=RECORD_SIZE_LIMIT)
            records = reader.records
            header_seen = False
            while True:
                offset = stream.tell()
                if header_seen and offset == size:
                    return  # ends on a record boundary without a footer: a recording that did not close
                try:
                    record = next(records)
                    inner = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
                except StopIteration:
                    return
                except (McapError, struct.error, ValueError, EOFError) as error:
                    if not header_seen:
                        raise BagError(
                            f"{self.path}: not a readable MCAP file (it ends or breaks before its "
                            "header record is complete)"
                        ) from error
                    self.problem = stopped_reason(self.path, offset, error, self.complete_chunks)
                    return
                header_seen = True
                if isinstance(record, Chunk):
                    self.complete_chunks += 1
                for item in inner:
                    if isinstance(item, Schema):
                        self.schemas[item.id] = item
                    elif isinstance(item, Channel):
                        self.channels[item.id] = item
                    elif isinstance(item, Message) and item.channel_id in self.channels:
                        yield self.channels[item.channel_id], item
                if isinstance(record, Footer):
                    return


def stopped_reason(path: Path, offset: int, error: Exception, chunks: int) -> str:
    if type(error).__name__ in ("EndOfFile",) or isinstance(error, (struct.error, EOFError)):
        what = "the file ends inside a record (recording interrupted)"
    else:
        what = f"corrupted record ({error})"
    return f"{path.name}: {what} at byte {offset}; the {chunks} complete chunks before it were read"


def iter_messages(
    folder: Path, topics: set[str] | None = None, problems: list[str] | None = None
) -> Iterator[RecordedMessage]:
    """The bag's messages in file order (= arrival order for our recorder). Reading stops at the first
    damaged record of each file; its description is appended to `problems` if given."""
    for path in bag_files(folder):
        scan = FileScan(path)
        for channel, message in scan.messages():
            if topics is None or channel.topic in topics:
                schema = scan.schemas.get(channel.schema_id)
                yield RecordedMessage(
                    channel.topic, schema.name if schema else "", message.log_time, message.data, channel_qos(channel)
                )
        if scan.problem and problems is not None:
            problems.append(scan.problem)


def summarise(folder: Path) -> BagSummary:
    """Topics, types, counts and time span: from the files' summaries, or rebuilt by a scan of the files
    that have none (a killed recording)."""
    files = bag_files(folder)
    topics: dict[str, TopicSummary] = {}
    start, end = 2**63 - 1, 0
    from_footer = True
    problems: list[str] = []
    for path in files:
        summary = None
        if has_footer(path):
            try:
                with path.open("rb") as stream:
                    summary = make_reader(stream).get_summary()
            except (McapError, struct.error, ValueError, EOFError):
                summary = None
        if summary is not None and summary.statistics is not None:
            stats = summary.statistics
            for cid, channel in summary.channels.items():
                schema = summary.schemas.get(channel.schema_id)
                entry = topics.setdefault(
                    channel.topic, TopicSummary(channel.topic, schema.name if schema else "", 0, channel_qos(channel))
                )
                entry.count += stats.channel_message_counts.get(cid, 0)
            if stats.message_count:
                start, end = min(start, stats.message_start_time), max(end, stats.message_end_time)
            continue
        from_footer = False
        scan = FileScan(path)
        for channel, message in scan.messages():
            schema = scan.schemas.get(channel.schema_id)
            entry = topics.setdefault(
                channel.topic, TopicSummary(channel.topic, schema.name if schema else "", 0, channel_qos(channel))
            )
            entry.count += 1
            start, end = min(start, message.log_time), max(end, message.log_time)
        for channel in scan.channels.values():
            schema = scan.schemas.get(channel.schema_id)
            topics.setdefault(
                channel.topic, TopicSummary(channel.topic, schema.name if schema else "", 0, channel_qos(channel))
            )
        if scan.problem:
            problems.append(scan.problem)
    if not any(t.count for t in topics.values()):
        start, end = 0, 0
    return BagSummary(folder, files, topics, start, end, from_footer, "; ".join(problems) or None)


def parse_offered_qos(text: str) -> list[dict]:
    """The offered QoS profiles a channel carries (rosbag2 v9 YAML), as dicts; [] if absent."""
    if not text:
        return []
    try:
        profiles = yaml.load(text, Loader=yaml.CSafeLoader)
    except yaml.YAMLError:
        return []
    return profiles if isinstance(profiles, list) else []
