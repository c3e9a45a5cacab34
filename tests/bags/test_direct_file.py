"""The bag writer's O_DIRECT file (iauv_tools.bags.direct_file): what is written reads back whole, after
every flush and after close, in pieces of any size; a file system that refuses O_DIRECT gets no file."""

from __future__ import annotations

import errno
import os
import random
from pathlib import Path

import pytest

from iauv_tools.bags import direct_file
from iauv_tools.bags.direct_file import BLOCK, STAGING_BYTES, DirectFile, open_direct


@pytest.fixture
def direct(tmp_path: Path) -> DirectFile:
    made = open_direct(tmp_path / "file")
    if made is None:
        pytest.skip(f"the file system of {tmp_path} refuses O_DIRECT")
    return made


def test_pieces_of_any_size_read_back_whole_after_every_flush_and_after_close(
    direct: DirectFile, tmp_path: Path
) -> None:
    path = tmp_path / "file"
    generator = random.Random(7)
    sizes = [1, BLOCK - 1, BLOCK, 3 * BLOCK + 5, STAGING_BYTES, STAGING_BYTES - 3, 2 * STAGING_BYTES + 11]
    sizes += [generator.randrange(1, 1_200_000) for _ in range(20)]
    written = bytearray()
    for k, size in enumerate(sizes):
        piece = generator.randbytes(size)
        assert direct.write(memoryview(piece) if k % 2 else piece) == size
        written += piece
        assert direct.tell() == len(written)
        if k % 3 == 0:
            direct.flush()
            assert path.read_bytes() == written  # everything, the last partial block cut back to its length
    direct.close()
    direct.close()  # again: nothing happens
    assert path.stat().st_size == len(written)
    assert path.read_bytes() == written


def test_a_flush_with_nothing_new_writes_nothing(
    direct: DirectFile, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    writes: list[int] = []
    real_pwrite = os.pwrite

    def counted(descriptor: int, data: memoryview, offset: int) -> int:
        writes.append(offset)
        return real_pwrite(descriptor, data, offset)

    monkeypatch.setattr(direct_file.os, "pwrite", counted)
    direct.flush()
    assert (tmp_path / "file").stat().st_size == 0 and not writes
    direct.write(b"abc")
    direct.flush()
    direct.flush()
    direct.write(b"")
    direct.flush()
    assert writes == [0]  # the partial block, once
    direct.write(b"def")
    direct.close()
    assert writes == [0, 0]  # the same block again, whole
    assert (tmp_path / "file").read_bytes() == b"abcdef"


def test_a_file_system_that_refuses_the_flag_gets_no_direct_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real_open = os.open

    def refusing_open(path: object, flags: int, mode: int = 0o777) -> int:
        if flags & os.O_DIRECT:
            raise OSError(errno.EINVAL, "Invalid argument")
        return real_open(path, flags, mode)

    monkeypatch.setattr(direct_file.os, "open", refusing_open)
    assert open_direct(tmp_path / "file") is None
    assert not (tmp_path / "file").exists()


def test_a_file_system_that_refuses_the_probe_leaves_no_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def refusing_pwrite(descriptor: int, data: memoryview, offset: int) -> int:
        raise OSError(errno.EINVAL, "Invalid argument")

    monkeypatch.setattr(direct_file.os, "pwrite", refusing_pwrite)
    assert open_direct(tmp_path / "file") is None
    assert not (tmp_path / "file").exists()


def test_an_existing_file_is_not_overwritten(tmp_path: Path) -> None:
    (tmp_path / "file").write_bytes(b"kept")
    with pytest.raises(FileExistsError):
        open_direct(tmp_path / "file")
    assert (tmp_path / "file").read_bytes() == b"kept"


def test_short_writes_are_resumed(direct: DirectFile, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The disk takes a block at a time (as pwrite may return less than asked): nothing is lost."""
    real_pwrite = os.pwrite

    def one_block_at_a_time(descriptor: int, data: memoryview, offset: int) -> int:
        return real_pwrite(descriptor, data[:BLOCK], offset)

    monkeypatch.setattr(direct_file.os, "pwrite", one_block_at_a_time)
    piece = random.Random(3).randbytes(5 * BLOCK + 17)
    direct.write(piece)
    direct.close()
    assert (tmp_path / "file").read_bytes() == piece
