"""Processes off the control loop (the recorder, the live view, the mission's orchestrator) at Linux's
SCHED_BATCH, so that their wake-ups do not preempt the simulator and the stack.

Every message a tick publishes also reaches the recorder (and the orchestrator, the live view), and
Fast DDS wakes each receiving process at once (a `sem_post` on its shared-memory port). Under the
normal policy a woken thread preempts the one running on its CPU when it has run less, as these
mostly idle threads always have: on 2 cores the simulator's or the stack's thread on the chain that
closes the loop was put aside for the recorder's copy of a message it does not wait for. A
SCHED_BATCH thread never preempts on waking (the kernel's `check_preempt_wakeup_fair`: "batch and
idle tasks do not preempt non-idle tasks"); it runs on a free CPU or at the next scheduler tick, with
the same share of CPU time as before (its nice value is unchanged), so it does not fall behind as a
niced recorder would. docs/architecture.md, "Off the control loop", has the figures.
"""

from __future__ import annotations

import os
from pathlib import Path


def run_as_batch() -> str | None:
    """Every thread of this process at SCHED_BATCH (sched(7)); threads started later inherit the policy
    of the thread that starts them, and so do child processes: call it after starting any process that
    must keep the normal policy. Any process may take it; where a sandbox forbids it (seccomp), the
    process keeps the normal policy and the reason is returned, for a warning."""
    for task in Path("/proc/self/task").iterdir():
        try:
            os.sched_setscheduler(int(task.name), os.SCHED_BATCH, os.sched_param(0))
        except ProcessLookupError:  # a thread that ended since the listing
            continue
        except OSError as error:
            return f"not at SCHED_BATCH ({error.strerror}): its wake-ups may preempt the control loop"
    return None
