"""`scripts/iauv report DIR`: metrics.json and figures of a mission, from its bag (interim: filled in by
the report issue)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any


def write_report(directory: Path) -> dict[str, Any]:
    metrics: dict[str, Any] = {"summary": []}
    (directory / "metrics.json").write_text(json.dumps(metrics, indent=2))
    return metrics


if __name__ == "__main__":
    write_report(Path(sys.argv[1]))
