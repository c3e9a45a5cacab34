"""`scripts/iauv report DIR`: redraw a mission's metrics and figures from its bag (iauv_mission.report)."""

from __future__ import annotations

import sys
from pathlib import Path

from iauv_mission.report import write_report

from iauv_tools.cli import build_parser


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["report", *argv])
    directory = Path(arguments.directory)
    try:
        metrics = write_report(directory)
    except (FileNotFoundError, ValueError) as error:
        print(f"scripts/iauv report: error: {error}", file=sys.stderr)
        return 2
    print(f"metrics in {directory / 'metrics.json'}, figures in {directory / 'figures'}")
    for line in metrics["summary"]:
        print(f"  {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
