"""The recorder's data path (iauv_common.ros._serialized_recording): the MCAP message records and
message indexes its ChunkBuilder lays out (MCAP specification, "Message", "Message Index"), and its
ChunkRecorder taking serialized messages from rcl subscriptions on its own thread, stamped with the
system time or with /clock's sim time."""

from __future__ import annotations

import ctypes
import struct
import time
from collections.abc import Iterator

import pytest
import rclpy
from iauv_common.ros._serialized_recording import ChunkBuilder, ChunkRecorder, message_type_support
from iauv_common.ros.lean_node import LeanNode
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Int32, String

from iauv_tools.bags.recorder import type_support, type_support_library
from tests.support.ros_harness import lean_node, wait_for

pytestmark = pytest.mark.process  # the ChunkRecorder's tests use DDS
MESSAGE = struct.Struct("<BQHIQQ")  # opcode, record length, channel, sequence, log time, publish time
RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)


def parse_records(records: bytes) -> list[tuple[int, int, int, bytes]]:
    """(offset, channel, log time, data) of each message record, read as the specification lays them out."""
    parsed = []
    offset = 0
    while offset < len(records):
        opcode, length, channel, sequence, log_time, publish_time = MESSAGE.unpack_from(records, offset)
        assert opcode == 0x05 and sequence == 0 and publish_time == log_time
        data_start = offset + MESSAGE.size
        data_end = offset + 9 + length
        parsed.append((offset, channel, log_time, bytes(records[data_start:data_end])))
        offset = data_end
    assert offset == len(records)
    return parsed


def index_entries(index: bytes) -> list[tuple[int, int]]:
    return list(struct.iter_unpack("<QQ", index))


def test_a_chunk_holds_message_records_that_its_indexes_point_at() -> None:
    builder = ChunkBuilder(1 << 20)
    messages = [(1, 30, b"abc"), (2, 10, bytearray(b"\x00" * 17)), (1, 20, memoryview(b"xyz!"))]
    for channel, log_time, data in messages:
        assert not builder.add(channel, log_time, data)
    records, start, end, indexes, counts = builder.take()
    assert isinstance(memoryview(records), memoryview) and memoryview(records).readonly
    parsed = parse_records(memoryview(records).tobytes())
    assert [(c, t, d) for _, c, t, d in parsed] == [(c, t, bytes(d)) for c, t, d in messages]
    assert (start, end) == (10, 30)  # the smallest and largest log time, not the first and last
    assert counts == {1: 2, 2: 1}
    offsets = {offset: (channel, log_time) for offset, channel, log_time, _ in parsed}
    for channel, index in indexes.items():
        for log_time, offset in index_entries(index):
            assert offsets[offset] == (channel, log_time)
    assert sum(len(index_entries(i)) for i in indexes.values()) == len(messages)
    assert builder.take() is None  # a new chunk begins, empty


def test_a_chunk_is_full_once_it_holds_more_than_the_chunk_size() -> None:
    builder = ChunkBuilder(150)
    record_bytes = MESSAGE.size + 40
    full = [builder.add(1, k, bytes(40)) for k in range(3)]
    assert record_bytes * 2 <= 150 < record_bytes * 3 and full == [False, False, True]
    assert len(builder.take()[0]) == 3 * record_bytes


def test_a_message_must_be_one_contiguous_buffer() -> None:
    with pytest.raises(ValueError):
        ChunkBuilder(100).add(1, 0, memoryview(bytes(8))[::2])


def capsule_pointer(capsule: object) -> int:
    get_pointer = ctypes.pythonapi.PyCapsule_GetPointer
    get_pointer.restype, get_pointer.argtypes = ctypes.c_void_p, [ctypes.py_object, ctypes.c_char_p]
    return get_pointer(capsule, None)  # unnamed, as rosidl's Python classes make them


def test_a_type_support_from_its_library_is_the_one_its_python_class_holds() -> None:
    for cls, msgtype in ((Clock, "rosgraph_msgs/msg/Clock"), (String, "std_msgs/msg/String")):
        cls.__class__.__import_type_support__()
        assert capsule_pointer(type_support(msgtype)) == capsule_pointer(cls._TYPE_SUPPORT)


def test_a_type_support_that_is_not_in_the_library_is_refused() -> None:
    library = str(type_support_library("std_msgs"))
    with pytest.raises(ValueError, match="no type support for std_msgs/msg/Nothing"):
        message_type_support(library, "std_msgs/msg/Nothing")
    with pytest.raises(ValueError, match="not a message type name"):
        message_type_support(library, "std_msgs/String")
    with pytest.raises(ValueError, match="cannot load"):
        message_type_support(library + ".missing", "std_msgs/msg/String")


@pytest.fixture
def node() -> Iterator[LeanNode]:
    with lean_node("data_path_test") as node:
        yield node


def recorder(node: LeanNode, chunk_size: int = 1 << 20, sim_time: bool = False) -> ChunkRecorder:
    clock = type_support("rosgraph_msgs/msg/Clock") if sim_time else None
    return ChunkRecorder(node.context.handle.pointer, node.handle.pointer, chunk_size, clock_type_support=clock)


def subscribe(data_path: ChunkRecorder, channel: int, topic: str, msgtype: str) -> None:
    data_path.subscribe(channel, topic, type_support(msgtype), reliable=True, transient_local=False, depth=100)


def taken(data_path: ChunkRecorder) -> list[tuple[int, int, bytes]]:
    """(channel, log time, data) of every message taken so far, the chunk in progress cut."""
    data_path.cut()
    return [(c, t, d) for records, *_ in data_path.take_chunks() for _, c, t, d in parse_records(bytes(records))]


def test_every_message_published_is_taken_with_its_channel_and_the_system_time(node: LeanNode) -> None:
    data_path = recorder(node)
    subscribe(data_path, 3, "/numbers", "std_msgs/msg/Int32")
    subscribe(data_path, 4, "/words", "std_msgs/msg/String")
    numbers = node.create_publisher(Int32, "/numbers", RELIABLE)
    words = node.create_publisher(String, "/words", RELIABLE)
    assert wait_for(lambda: data_path.publisher_count(3) == 1 and data_path.publisher_count(4) == 1)
    before = time.time_ns()
    for k in range(50):
        numbers.publish(Int32(data=k))
        words.publish(String(data=f"w{k}"))
    messages: list[tuple[int, int, bytes]] = []
    assert wait_for(lambda: len(messages.extend(taken(data_path)) or messages) == 100)
    after = time.time_ns()
    data_path.stop()
    assert [d for c, _, d in messages if c == 3] == [serialize_message(Int32(data=k)) for k in range(50)]
    assert [d for c, _, d in messages if c == 4] == [serialize_message(String(data=f"w{k}")) for k in range(50)]
    stamps = [t for _, t, _ in messages]
    assert before <= stamps[0] and stamps == sorted(stamps) and stamps[-1] <= after


def test_on_sim_time_messages_are_stamped_with_the_last_clock(node: LeanNode) -> None:
    """Each step waits for the data path to have taken what came before it, so that a slow machine
    does not let a later /clock overtake a message."""
    data_path = recorder(node, sim_time=True)
    subscribe(data_path, 1, "/numbers", "std_msgs/msg/Int32")
    subscribe(data_path, 2, "/probe", "std_msgs/msg/Int32")
    numbers = node.create_publisher(Int32, "/numbers", RELIABLE)
    probe = node.create_publisher(Int32, "/probe", RELIABLE)
    clock = node.create_publisher(Clock, "/clock", 1)
    assert wait_for(lambda: data_path.publisher_count(1) == data_path.publisher_count(2) == 1)
    assert wait_for(lambda: clock.get_subscription_count() == 1)
    messages: list[tuple[int, int, bytes]] = []

    def numbers_taken() -> list[tuple[int, bytes]]:
        messages.extend(taken(data_path))
        return [(t, d) for c, t, d in messages if c == 1]

    numbers.publish(Int32(data=0))  # before any /clock: 0, as rclpy's clocks
    assert wait_for(lambda: len(numbers_taken()) == 1, timeout=30.0)
    for count, sec in enumerate((5, 7), start=2):
        stamp = sec * 10**9 + 250
        clock.publish(Clock(clock=rclpy.time.Time(seconds=sec, nanoseconds=250).to_msg()))

        def clock_followed(stamp: int = stamp) -> bool:
            probe.publish(Int32(data=0))  # a probe taken with this stamp: the clock is set
            numbers_taken()
            return any(c == 2 and t == stamp for c, t, _ in messages)

        assert wait_for(clock_followed, timeout=30.0)
        numbers.publish(Int32(data=sec))
        assert wait_for(lambda count=count: len(numbers_taken()) == count, timeout=30.0)
    data_path.stop()
    assert numbers_taken() == [
        (0, serialize_message(Int32(data=0))),
        (5 * 10**9 + 250, serialize_message(Int32(data=5))),
        (7 * 10**9 + 250, serialize_message(Int32(data=7))),
    ]


def test_full_chunks_are_finished_in_order_and_stop_keeps_what_was_taken(node: LeanNode) -> None:
    """42 records of 39 bytes in chunks of more than 160: eight full chunks of five, and a chunk of
    at most two in progress when the data path stops (as many as it had taken by then)."""
    data_path = recorder(node, chunk_size=160)
    subscribe(data_path, 1, "/numbers", "std_msgs/msg/Int32")
    numbers = node.create_publisher(Int32, "/numbers", RELIABLE)
    assert wait_for(lambda: data_path.publisher_count(1) == 1)
    for k in range(42):
        numbers.publish(Int32(data=k))
    chunks: list = []
    assert wait_for(lambda: sum(c[4][1] for c in chunks.extend(data_path.take_chunks()) or chunks) >= 40, 30.0)
    data_path.stop()
    data_path.cut()
    chunks += data_path.take_chunks()
    assert all(len(records) > 160 for records, *_ in chunks[:8]) and len(chunks) in (8, 9)
    data = [d for records, *_ in chunks for _, _, _, d in parse_records(bytes(records))]
    assert 40 <= len(data) <= 42 and data == [serialize_message(Int32(data=k)) for k in range(len(data))]
    numbers.publish(Int32(data=99))  # after stop: not taken
    time.sleep(0.2)
    assert taken(data_path) == []


def test_a_channel_without_a_subscription_has_no_publisher_count(node: LeanNode) -> None:
    data_path = recorder(node)
    with pytest.raises(IndexError):
        data_path.publisher_count(9)
    data_path.stop()
