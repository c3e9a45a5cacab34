"""`scripts/iauv bench`: run the benchmarks under benchmarks/ and print their figures.

Each benchmark module defines run() -> {figure name: value}. Figures are printed and written to
results/bench.json. Benchmarks measure; tests check behaviour and never depend on the machine's speed.
"""

from __future__ import annotations

import importlib
import json
import sys
import time
from pathlib import Path

from iauv_tools.cli import build_parser

REPO = Path(__file__).resolve().parents[2]
BENCHMARKS = ["physics", "simulator_node", "perception", "executor", "bags", "mission", "realtime", "campaign"]


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["bench", *argv])
    if arguments.list:
        print("\n".join(BENCHMARKS))
        return 0
    names = arguments.names or BENCHMARKS
    unknown = [n for n in names if n not in BENCHMARKS]
    if unknown:
        print(
            f"scripts/iauv bench: unknown benchmark(s) {', '.join(unknown)}; known: {', '.join(BENCHMARKS)}",
            file=sys.stderr,
        )
        return 2
    sys.path.insert(0, str(REPO))
    results: dict[str, dict[str, float]] = {}
    for name in names:
        start = time.perf_counter()
        figures = importlib.import_module(f"benchmarks.{name}").run()
        results[name] = figures
        print(f"== {name} ({time.perf_counter() - start:.0f} s)")
        for figure, value in figures.items():
            print(f"   {figure:<60} {value:12.4g}")
    output = REPO / "results" / "bench.json"
    output.parent.mkdir(exist_ok=True)
    previous = json.loads(output.read_text()) if output.exists() else {}
    previous.update(results)
    output.write_text(json.dumps(previous, indent=2, sort_keys=True))
    print(f"figures written to {output.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
