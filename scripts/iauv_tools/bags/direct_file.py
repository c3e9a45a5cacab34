"""An append-only file written with O_DIRECT: the bag writer's .mcap file where the file system allows it.

The bytes written go to a staging buffer (page-aligned anonymous memory) and from there to the disk a
STAGING_BYTES piece at a time, past the page cache: no page cache pages to be allocated, filled,
written back and dropped again, which cost a recording more than the rest of its writing
(docs/architecture.md, "The recorder's data path"). Writing 200 MiB in 1 MiB pieces costs 0.10-0.14
ms/MB of CPU this way, the copy into the staging buffer included, and 0.30-0.32 ms/MB through the page
cache with its pages written back and dropped every 8 MiB (the release BagWriter does otherwise).

O_DIRECT writes whole blocks at block-aligned offsets. `flush` therefore writes the last, partial
block padded with zeros and then cuts the file back to its true length; the next piece starts by
writing that block again, whole. Between two flushes up to STAGING_BYTES are in this process's memory
only (a buffered file keeps only its buffer so, and the page cache holds the rest); after `flush` the
file holds everything written, which is what a bag promises of a killed recorder (bags.writer).
"""

from __future__ import annotations

import errno
import mmap
import os
from pathlib import Path

# [B] the alignment of offsets, lengths and memory: a multiple of every disk's logical block size
# (512 or 4096 bytes); a file system that needs more refuses the probe and the file is not direct.
BLOCK = 4096
# [B] how much is written to the disk at a time: as much as BagWriter gave back to the page cache at a
# time (writer.RELEASE_BYTES), a multiple of BLOCK.
STAGING_BYTES = 8 * 1024 * 1024


class DirectFile:
    """The file open with O_DIRECT on `descriptor`, written from its start; `open_direct` makes one
    where the file system allows it."""

    def __init__(self, descriptor: int) -> None:
        self.descriptor = descriptor
        self.staging = mmap.mmap(-1, STAGING_BYTES)  # anonymous: page-aligned, as O_DIRECT needs
        self.view = memoryview(self.staging)
        self.offset = 0  # [B] where staging[0] goes in the file (a multiple of BLOCK)
        self.fill = 0  # [B] of staging in use
        self.unflushed = False  # written to since the last flush
        self.closed = False

    def write(self, data: bytes | bytearray | memoryview) -> int:
        """Append `data`; whenever the staging buffer is full, it goes to the disk."""
        source = memoryview(data).cast("B")
        size = len(source)
        self.unflushed |= size > 0
        while source:
            taken = min(len(source), STAGING_BYTES - self.fill)
            self.view[self.fill : self.fill + taken] = source[:taken]
            self.fill += taken
            source = source[taken:]
            if self.fill == STAGING_BYTES:
                self.write_out(STAGING_BYTES)
                self.offset += STAGING_BYTES
                self.fill = 0
        return size

    def tell(self) -> int:
        """The file's length once flushed [B]."""
        return self.offset + self.fill

    def fileno(self) -> int:
        return self.descriptor

    def flush(self) -> None:
        """Write everything to the file: the whole blocks, then the last one padded, and cut the file
        back to its length. The last block's bytes stay at the start of the staging buffer. Nothing is
        written if nothing was since the last flush."""
        if not self.unflushed:
            return
        self.unflushed = False
        whole = self.fill - self.fill % BLOCK
        if self.fill > whole:
            padded = whole + BLOCK
            self.view[self.fill : padded] = bytes(padded - self.fill)
            self.write_out(padded)
            os.ftruncate(self.descriptor, self.tell())
        else:
            self.write_out(whole)
        if whole:
            self.view[: self.fill - whole] = self.view[whole : self.fill]
            self.offset += whole
            self.fill -= whole

    def write_out(self, length: int) -> None:
        """staging[:length] to the file at `offset` (length a multiple of BLOCK), short writes resumed."""
        done = 0
        while done < length:
            done += os.pwrite(self.descriptor, self.view[done:length], self.offset + done)

    def close(self) -> None:
        """Flush and close; closing again does nothing. The descriptor is closed even if the flush fails
        (a file system with no room left), which then raises."""
        if self.closed:
            return
        try:
            self.flush()
        finally:
            self.abandon()

    def abandon(self) -> None:
        """Close without writing what was not flushed (the staging buffer goes with this object)."""
        self.closed = True
        os.close(self.descriptor)


def open_direct(path: Path) -> DirectFile | None:
    """A new, empty file at `path` (which must not exist) written with O_DIRECT, or None with no file
    made where the file system does not take O_DIRECT writes of BLOCK-aligned blocks (it refuses the
    flag, as some do, or the probe: one zero block written and cut again)."""
    try:
        descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_DIRECT, 0o644)
    except OSError as error:
        if error.errno != errno.EINVAL:
            raise
        return None
    direct = DirectFile(descriptor)
    try:
        direct.write_out(BLOCK)
        os.ftruncate(descriptor, 0)
    except OSError as error:
        direct.abandon()
        path.unlink()
        if error.errno != errno.EINVAL:
            raise
        return None
    return direct
