"""python -m iauv_tools.report DIR (scripts/iauv report)."""

import sys
from pathlib import Path

from iauv_tools.cli import build_parser
from iauv_tools.report import write_report

arguments = build_parser().parse_args(["report", *sys.argv[1:]])
try:
    metrics = write_report(Path(arguments.directory))
except (FileNotFoundError, ValueError) as error:
    print(f"scripts/iauv report: error: {error}", file=sys.stderr)
    sys.exit(2)
print(f"metrics in {Path(arguments.directory) / 'metrics.json'}, figures in {Path(arguments.directory) / 'figures'}")
for line in metrics["summary"]:
    print(f"  {line}")
