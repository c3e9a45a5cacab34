"""Fast DDS segments left by processes that are gone (iauv_tools.shared_memory): removed; those of
live processes, young ones and every other file kept."""

from __future__ import annotations

import fcntl
import os
import time
from pathlib import Path

from iauv_tools.shared_memory import MINIMUM_AGE, remove_stale_segments


def segment(directory: Path, name: str, age: float) -> tuple[Path, Path]:
    data, lock = directory / name, directory / f"{name}_el"
    data.write_bytes(bytes(4096))
    lock.write_bytes(b"")
    stamp = time.time() - age
    for path in (data, lock):
        os.utime(path, (stamp, stamp))
    return data, lock


def test_only_the_old_segments_nobody_holds_are_removed(tmp_path: Path) -> None:
    dead = segment(tmp_path, "fastrtps_0123456789abcdef", 2 * MINIMUM_AGE)
    alive = segment(tmp_path, "fastrtps_fedcba9876543210", 2 * MINIMUM_AGE)
    young = segment(tmp_path, "fastrtps_00000000deadbeef", 0.1 * MINIMUM_AGE)
    others = [tmp_path / n for n in ("fastrtps_port7413", "fastrtps_port7413_el", "sem.fastrtps_port7413_mutex")]
    for path in others:
        path.write_bytes(b"")
        os.utime(path, (time.time() - 2 * MINIMUM_AGE,) * 2)
    with open(alive[1], "rb") as owner:
        fcntl.flock(owner, fcntl.LOCK_EX)  # as a live participant holds its segment's lock file
        assert remove_stale_segments(tmp_path) == 1
        assert remove_stale_segments(tmp_path) == 0
    assert not any(p.exists() for p in dead)
    assert all(p.exists() for p in (*alive, *young, *others))


def test_a_lock_file_whose_segment_is_gone_is_removed_and_a_missing_directory_is_nothing(tmp_path: Path) -> None:
    _, lock = segment(tmp_path, "fastrtps_0123456789abcdef", 2 * MINIMUM_AGE)
    (tmp_path / "fastrtps_0123456789abcdef").unlink()
    assert remove_stale_segments(tmp_path) == 1 and not lock.exists()
    assert remove_stale_segments(tmp_path / "absent") == 0
