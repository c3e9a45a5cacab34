"""iauv_tools.scheduling.run_as_batch: every thread of the process at SCHED_BATCH, those it had and
those it starts later, and the processes it starts after it (why the mission calls it only once its
processes run). In a process of its own: the test runner's children must keep the normal policy. Where
the policy is refused, the process goes on and says why."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys

import pytest

from iauv_tools.environment import REPO
from iauv_tools.scheduling import run_as_batch

pytestmark = pytest.mark.process

PROBE = """
import json, os, subprocess, sys, threading
from iauv_tools.scheduling import run_as_batch

def policy() -> int:
    return os.sched_getscheduler(threading.get_native_id())

release = threading.Event()
seen = {}
def waiting() -> None:
    release.wait()
    seen["earlier thread"] = policy()
earlier = threading.Thread(target=waiting)
earlier.start()
child = "import os; print(os.sched_getscheduler(0))"
seen["child started before"] = subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE)
assert run_as_batch() is None
seen["main thread"] = policy()
later = threading.Thread(target=lambda: seen.__setitem__("later thread", policy()))
later.start()
later.join()
release.set()
earlier.join()
seen["child started before"] = int(seen["child started before"].communicate()[0])
seen["child started after"] = int(subprocess.run([sys.executable, "-c", child], capture_output=True).stdout)
print(json.dumps(seen))
"""


def test_every_thread_and_every_later_child_runs_at_batch_and_an_earlier_child_keeps_its_policy() -> None:
    result = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, cwd=REPO, timeout=60)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout)
    batch = {k: v for k, v in seen.items() if k != "child started before"}
    assert batch == dict.fromkeys(batch, os.SCHED_BATCH) and len(batch) == 4, seen
    assert seen["child started before"] == os.SCHED_OTHER, seen


def test_a_refused_policy_is_said_and_the_process_goes_on(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*_: object) -> None:
        raise PermissionError(errno.EPERM, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    problem = run_as_batch()
    assert problem is not None and "Operation not permitted" in problem and "SCHED_BATCH" in problem
