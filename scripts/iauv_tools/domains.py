"""A ROS_DOMAIN_ID of its own for each test session, so that parallel sessions never see each other.

An ID is held through an exclusive flock on a file in a machine-wide directory for as long as the
session runs; the lock dies with the process, so a crashed session never leaks its ID.
Standard library only.
"""

from __future__ import annotations

import fcntl
import os
import tempfile
from pathlib import Path
from typing import IO

LOCK_DIRECTORY = Path(tempfile.gettempdir()) / "iauv-ros-domain-locks"
# 1..101 are valid on Linux with the default Fast DDS port mapping for many participants per
# domain (ROS 2 docs, "The ROS_DOMAIN_ID"); 0 stays free for the user's own graph.
FIRST_ID = 1
LAST_ID = 101


class DomainLease:
    """An exclusively held ROS_DOMAIN_ID; release() or process exit frees it."""

    def __init__(self, domain_id: int, handle: IO[str]) -> None:
        self.domain_id = domain_id
        self._handle = handle

    def release(self) -> None:
        fcntl.flock(self._handle, fcntl.LOCK_UN)
        self._handle.close()


def acquire_domain_id() -> DomainLease:
    LOCK_DIRECTORY.mkdir(parents=True, exist_ok=True)
    span = LAST_ID - FIRST_ID + 1
    start = os.getpid() % span
    for offset in range(span):
        domain_id = FIRST_ID + (start + offset) % span
        handle = open(LOCK_DIRECTORY / f"{domain_id}.lock", "w")  # noqa: SIM115 - held for the lease
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            continue
        handle.write(f"{os.getpid()}\n")
        handle.flush()
        return DomainLease(domain_id, handle)
    raise RuntimeError(f"all ROS domain IDs {FIRST_ID}..{LAST_ID} are in use on this machine")
