"""Campaign throughput on this machine: campaigns/smoke.yaml (4 missions) on a LocalCluster of 2
workers against the same missions one after another (1 worker), in missions per hour of wall time.
"""

from __future__ import annotations

import subprocess
import tempfile
import time
from pathlib import Path

from iauv_tools.campaign.results import read_table
from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
SPEC = REPO / "campaigns" / "smoke.yaml"


def campaign(out: Path, workers: int) -> tuple[float, int, int]:
    started = time.monotonic()
    subprocess.run(
        [IAUV, "campaign", str(SPEC), "--out", str(out), "--workers", str(workers), "--keep-bags", "none"],
        check=True,
        capture_output=True,
    )
    wall = time.monotonic() - started
    rows = read_table(out)
    return wall, len(rows), sum(bool(r["completed"]) for r in rows)


def run() -> dict[str, float]:
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as folder:
        for workers in (1, 2):
            wall, runs, completed = campaign(Path(folder) / f"w{workers}", workers)
            figures[f"{workers} worker(s): missions per hour"] = 3600.0 * runs / wall
            figures[f"{workers} worker(s): wall time [s]"] = wall
            figures[f"{workers} worker(s): completed of {runs}"] = completed
    return figures
