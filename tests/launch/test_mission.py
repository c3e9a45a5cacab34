"""iauv_tools.launch.mission.follow: the console says each transition once, in order, as the monitor
learns of it; a fast host's short phase is not lost between two progress lines."""

from __future__ import annotations

import threading
import time
from typing import Any

from iauv_common.contract import Phase

from iauv_msgs.msg import MissionPhase
from iauv_tools.launch.mission import follow, transition_line
from iauv_tools.launch.mission_config import load_mission_config


class ScriptedMonitor:
    """What `follow` reads of iauv_tools.launch.monitor.MissionMonitor, its history filled from a thread."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.history: list[dict[str, Any]] = []
        self.phase: MissionPhase | None = None
        self.sim_time = 0.0
        self.stack_ready = None
        self.aborted: list[str] = []

    def abort(self, reason: str) -> None:
        self.aborted.append(reason)

    def run(self, steps: list[dict[str, Any]]) -> None:
        """Each step 20 ms after the last (several between two of follow's 50 ms polls), then COMPLETED."""
        for step in steps:
            time.sleep(0.02)
            with self.lock:
                self.history.append(step)
                self.sim_time = step["time"]
        self.phase = MissionPhase(phase=int(Phase.COMPLETED), name="COMPLETED")
        self.phase.phase_start.sec = int(self.sim_time)
        self.sim_time += 1000.0  # past post_completion_time


def test_each_transition_is_said_once_in_order_however_close_together_they_come() -> None:
    phases = [(0.0, "NAVIGATION"), (4.1, "TRACKING"), (4.2, "POSITIONING"), (0.0, "RESTART"), (0.0, "NAVIGATION")]
    steps = [{"time": t, "phase": p, "reason": f"{p} reason"} for t, p in [*phases, (9.0, "COMPLETED")]]
    monitor = ScriptedMonitor()
    said: list[str] = []
    scripted = threading.Thread(target=monitor.run, args=(steps,))
    scripted.start()
    failure = follow(monitor, [], load_mission_config(None, "ideal", 0.25, 1, None), said.append, time.monotonic())
    scripted.join()
    assert failure is None and not monitor.aborted
    assert [line for line in said if line.startswith("phase ")] == [transition_line(s) for s in steps]
    assert transition_line(steps[1]) == "phase TRACKING at 4.10 s: TRACKING reason"
