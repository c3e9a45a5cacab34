"""Children that stop when the process that started them dies: PR_SET_PDEATHSIG (prctl(2)).

The orchestrator starts the recorder, the stack and the simulator in sessions of their own, so that a
signal to one group reaches one process; a campaign's worker starts each mission so too. Without this,
a parent that died without stopping them (SIGKILL, the OOM killer, a crash) left them running in their
ROS domain: the simulator stepping, the stack answering, the recorder filling the disk. With it, the
kernel sends each child SIGTERM when its parent dies, which every process of ours handles as Ctrl-C
(iauv_common.ros.spinning, the recorder: the bag is closed properly).

The signal is tied to the thread that forked the child: the caller starts children from a thread
that lives as long as they should (the orchestrator's main thread; a worker's thread waits on its
mission until it ends).
"""

from __future__ import annotations

import ctypes
import os
import signal
from collections.abc import Callable

PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
_PRCTL = ctypes.CDLL(None, use_errno=True).prctl  # resolved here, not in the child between fork and exec
PARENT_GONE_STATUS = 125  # the child's exit status when its parent died before the request was made


def terminated_with_parent() -> Callable[[], None]:
    """A `preexec_fn` for subprocess.Popen: the child asks for SIGTERM on its parent's death. A parent
    that died between the fork and the request (the child then has another parent already) makes the
    child exit at once with PARENT_GONE_STATUS instead of running unwatched."""
    parent = os.getpid()

    def request() -> None:
        if _PRCTL(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) != 0 or os.getppid() != parent:
            os._exit(PARENT_GONE_STATUS)

    return request
