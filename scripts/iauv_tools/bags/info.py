"""`scripts/iauv bag info DIR`: duration, topics, types, counts and rates of a bag.

A bag a killed recorder left without its summary is scanned, and the output says so. A folder that is
not a bag gives one clear line and exit status 1, never a traceback. A file cut inside a record or
corrupted (CRC) is summarised up to the damage, which is named, and the exit status is 1 too; one that
merely lacks its summary (it ends after a complete record) is summarised with status 0.
"""

from __future__ import annotations

import sys
from datetime import UTC, datetime
from pathlib import Path

from iauv_tools.bags.read import BagError, BagSummary, summarise
from iauv_tools.cli import build_parser

# Log times below this are sim time counted from the simulator's start, not the Unix epoch (1e9 s
# is 2001; a simulation would have to run 31 years to reach it).
EPOCH_THRESHOLD_NS = 10**18


def describe_time(ns: int) -> str:
    if ns < EPOCH_THRESHOLD_NS:
        return f"{ns * 1e-9:.3f} s (sim time)"
    return datetime.fromtimestamp(ns * 1e-9, tz=UTC).isoformat(timespec="milliseconds")


def format_summary(summary: BagSummary) -> str:
    size = sum(path.stat().st_size for path in summary.files)
    lines = [
        f"Bag:        {summary.folder}",
        f"Files:      {', '.join(p.name for p in summary.files)} ({size / 1e6:.1f} MB)",
        "Summary:    "
        + (
            "from the file footer"
            if summary.from_footer
            else "rebuilt by scanning the file (no summary: the recording did not close normally)"
        ),
    ]
    if summary.problem:
        lines.append(f"Stopped:    {summary.problem}")
    lines += [
        f"Duration:   {summary.duration_s:.3f} s",
        f"Start:      {describe_time(summary.start_ns)}",
        f"End:        {describe_time(summary.end_ns)}",
        f"Messages:   {summary.message_count}",
        f"Topics:     {len(summary.topics)}",
    ]
    width = max((len(t) for t in summary.topics), default=5)
    type_width = max((len(t.msgtype) for t in summary.topics.values()), default=4)
    for name in sorted(summary.topics):
        topic = summary.topics[name]
        rate = topic.count / summary.duration_s if summary.duration_s > 0 else 0.0
        lines.append(f"  {name:<{width}}  {topic.msgtype:<{type_width}}  {topic.count:>8} msgs  {rate:9.2f} Hz")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["bag", *argv])
    try:
        summary = summarise(Path(arguments.bag))
    except (BagError, OSError) as error:
        print(f"scripts/iauv bag info: {error}", file=sys.stderr)
        return 1
    print(format_summary(summary))
    if summary.problem:
        print(f"scripts/iauv bag info: {summary.problem}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
