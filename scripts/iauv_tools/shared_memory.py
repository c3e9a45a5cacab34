"""Fast DDS shared-memory segments that outlived their process, removed. Standard library only.

Fast DDS's shared-memory transport gives each participant a segment in /dev/shm named fastrtps_ and
16 characters, and holds an exclusive flock on its lock file (the segment's name and `_el`) for as
long as the process lives. A process that is killed leaves both behind: a campaign whose missions are
stopped at their timeouts, an interrupted test suite, a mission ended with SIGKILL. On /dev/shm, a
tmpfs, they take memory, and they pile up (1.4 GB in 1214 files on the development machine after some
weeks). Fast DDS's own `fastdds shm clean` (not in the Python wheels) removes them the same way: a
segment whose lock file no process holds belongs to no live participant. A segment younger than
MINIMUM_AGE is left, so that a process that has just created its segment and not yet locked it keeps
it. Ports (fastrtps_port and a number) are left alone: Fast DDS reuses their numbers, so they do not
pile up.
"""

from __future__ import annotations

import fcntl
import os
import re
import time
from pathlib import Path

SHARED_MEMORY = Path("/dev/shm")
MINIMUM_AGE = 60.0  # [s] since the segment or its lock file last changed
SEGMENT_LOCK = re.compile(r"^fastrtps_[0-9a-z]{16}_el$")


def held(lock: Path) -> bool:
    """Whether a process holds the flock of `lock` (or it cannot be told: then it counts as held)."""
    try:
        with open(lock, "rb") as stream:
            fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)  # released when the file closes
    except OSError:
        return True
    return False


def last_change(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except FileNotFoundError:
        return float("-inf")


def remove_stale_segments(directory: Path = SHARED_MEMORY, now: float | None = None) -> int:
    """Remove every segment (and its lock file) of `directory` that no process holds and that has not
    changed for MINIMUM_AGE; returns how many were removed. Files that cannot be removed (another
    user's) are left."""
    now = time.time() if now is None else now
    try:
        names = os.listdir(directory)
    except OSError:
        return 0
    removed = 0
    for name in names:
        if not SEGMENT_LOCK.match(name):
            continue
        lock = directory / name
        segment = directory / name.removesuffix("_el")
        if now - max(last_change(lock), last_change(segment)) < MINIMUM_AGE or held(lock):
            continue
        try:
            segment.unlink(missing_ok=True)
            lock.unlink(missing_ok=True)
        except OSError:
            continue
        removed += 1
    return removed
