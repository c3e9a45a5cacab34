"""Running `scripts/iauv mission` from tests and collecting what it wrote."""

from __future__ import annotations

import json
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
MissionRunner = Callable[[str, float], dict[str, Any]]


def run_mission(out: Path, speed: float, sensors: str) -> dict[str, Any]:
    completed = subprocess.run(
        [IAUV, "mission", "--speed", str(speed), "--sensors", sensors, "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    metrics = json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").is_file() else {}
    return {
        "returncode": completed.returncode,
        "stderr": completed.stderr,
        "metrics": metrics,
        "out": out,
        "speed": speed,
        "sensors": sensors,
    }
