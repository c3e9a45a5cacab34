"""A campaign's results: one row per run, in Parquet (pyarrow) and CSV, and the statistics of its
report (success rate per cell with its Wilson 95% interval, why runs failed by phase). Pure but for
the files.
"""

from __future__ import annotations

import json
import math
import statistics
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.csv
import pyarrow.parquet
from iauv_common.atomic_files import write_json_atomically
from iauv_common.validation import ConfigurationError

from iauv_tools.campaign.run import RESULT, finished_result, mission_digest, run_directory, variable_columns
from iauv_tools.campaign.success import shortfalls

Z95 = 1.959963984540054  # the standard normal's 97.5% quantile
# Issue 15, target 6: over a mission's pose estimates, the median position error, its 95th percentile and
# the median rotation error at most these [m, m, rad].
POSE_TARGETS = {"pose_error_median": 0.005, "pose_error_p95": 0.020, "pose_angle_error_median": math.radians(2.0)}


def wilson_interval(successes: int, runs: int, z: float = Z95) -> tuple[float, float]:
    """Wilson's score interval of a binomial proportion (95% for the default z); (0, 1) for no runs."""
    if runs == 0:
        return 0.0, 1.0
    p = successes / runs
    denominator = 1.0 + z * z / runs
    centre = (p + z * z / (2 * runs)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / runs + z * z / (4 * runs * runs)) / denominator
    # The interval holds p; rounding may leave an end a hair on the wrong side of it (at p = 1, n = 2
    # the upper end came out below 1, and the report's error bars refused the negative length).
    return min(max(0.0, centre - half), p), max(min(1.0, centre + half), p)


def collect_rows(out: Path) -> list[dict[str, Any]]:
    """Every finished run's row under out/runs, in run order; a row written before success was judged
    in the world (no `success`) is judged from its run's metrics.json."""
    rows = []
    for path in sorted((out / "runs").glob(f"*/{RESULT}")):
        row = json.loads(path.read_text())
        if "success" not in row:
            metrics_file = path.parent / "mission" / "metrics.json"
            metrics = json.loads(metrics_file.read_text()) if metrics_file.is_file() else {}
            missing = shortfalls(row["outcome"], metrics)
            row |= {"success": not missing, "shortfalls": "; ".join(missing)}
        rows.append(row)
    return sorted(rows, key=lambda r: r["index"])


def write_tables(out: Path, rows: list[dict[str, Any]]) -> None:
    """results.parquet and results.csv, every column present in some row (missing values null)."""
    columns: dict[str, None] = {}
    for row in rows:
        for key in row:
            columns.setdefault(key)
    table = pa.Table.from_pylist([{k: row.get(k) for k in columns} for row in rows])
    pyarrow.parquet.write_table(table, out / "results.parquet")
    pyarrow.csv.write_csv(table, out / "results.csv")


def read_table(out: Path) -> list[dict[str, Any]]:
    return read_any_table(out / "results.parquet")


def read_any_table(path: Path) -> list[dict[str, Any]]:
    """The rows of a results.parquet or of a results.csv (a published report's), as write_tables wrote
    them: in the CSV a quoted cell is text (an empty one too), an unquoted empty cell is null, the
    others numbers and booleans, floats to the last digit."""
    if path.suffix == ".parquet":
        return pyarrow.parquet.read_table(path).to_pylist()
    options = pyarrow.csv.ConvertOptions(quoted_strings_can_be_null=False)
    return pyarrow.csv.read_csv(path, convert_options=options).to_pylist()


def row_problem(row: dict[str, Any], run: dict[str, Any], source: str) -> str | None:
    """Why `row` (from `source`) is not a row of `run`: its index, variables or mission digest are not
    the run's; None when it is (a row without mission_digest, written before it existed, passes)."""
    theirs = {k: v for k, v in row.items() if k.startswith("var_") and v is not None}  # null: not its variable
    if row.get("index") != run["index"] or theirs != variable_columns(run["variables"]):
        return f"{source}: run {run['run_id']} has other variables than this campaign's: {theirs}"
    if row.get("mission_digest") not in (None, mission_digest(run)):
        return f"{source}: run {run['run_id']}'s mission had other settings than this campaign's"
    return None


def check_finished_runs(out: Path, runs: list[dict[str, Any]]) -> int:
    """Before --resume counts the runs finished in `out` as done: each one's row must be its run's
    (row_problem), else ConfigurationError names each that is not (a folder of a twin spec, whose runs
    have the same ids and other settings, say). Returns how many carry no mission_digest to check."""
    problems, unchecked = [], 0
    for run in runs:
        row = finished_result(out, run)
        if row is None:
            continue
        problem = row_problem(row, run, str(run_directory(out, run) / RESULT))
        if problem:
            problems.append(problem)
        unchecked += row.get("mission_digest") is None
    if problems:
        raise ConfigurationError(problems)
    return unchecked


def adopt_finished_runs(
    out: Path, runs: list[dict[str, Any]], rows: list[dict[str, Any]], source: str
) -> tuple[int, int]:
    """Count the rows of another folder's table (`source`, e.g. a published report's results.csv) as
    finished runs of this campaign: each row's result.json goes into its run's folder under `out`, with
    `imported_from` naming the table, so that --resume runs only the others. A run already finished in
    `out` keeps its own row. Returns how many rows were adopted and how many of those had no
    mission_digest to check (rows written before it existed). ConfigurationError (and nothing written)
    names each row that is not one of `runs`: its id unknown, or not the run's (row_problem)."""
    by_id = {r["run_id"]: r for r in runs}
    problems = []
    for row in rows:
        run = by_id.get(row.get("run_id"))
        if run is None:
            problems.append(f"{source}: run {row.get('run_id')} is not one of this campaign's")
        elif problem := row_problem(row, run, source):
            problems.append(problem)
    if problems:
        raise ConfigurationError(problems)
    adopted = unchecked = 0
    for row in rows:
        folder = run_directory(out, by_id[row["run_id"]])
        if (folder / RESULT).is_file():
            continue
        folder.mkdir(parents=True, exist_ok=True)
        own = {k: v for k, v in row.items() if not (k.startswith("var_") and v is None)}
        write_json_atomically(folder / RESULT, own | {"imported_from": source})
        adopted += 1
        unchecked += row.get("mission_digest") is None
    return adopted, unchecked


def swept_variables(rows: list[dict[str, Any]]) -> list[str]:
    """The var_ columns that take more than one value."""
    names = sorted({k for r in rows for k in r if k.startswith("var_")})
    return [n for n in names if len({json.dumps(r.get(n)) for r in rows}) > 1]


def cells(rows: list[dict[str, Any]], seed_name: str = "var_seed") -> list[dict[str, Any]]:
    """Success per cell (the swept variables but the seed), with its Wilson interval."""
    keys = [v for v in swept_variables(rows) if v != seed_name]
    groups: dict[tuple, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        groups[tuple(json.dumps(row.get(k)) for k in keys)].append(row)
    table = []
    for key, members in sorted(groups.items()):
        successes = sum(bool(r.get("success")) for r in members)
        low, high = wilson_interval(successes, len(members))
        table.append(
            {
                **{k.removeprefix("var_"): json.loads(v) for k, v in zip(keys, key, strict=True)},
                "runs": len(members),
                "succeeded": successes,
                "success_rate": successes / len(members),
                "wilson_low": low,
                "wilson_high": high,
            }
        )
    return table


def abort_reasons(rows: list[dict[str, Any]]) -> list[tuple[str, str, int]]:
    """(phase it aborted in, reason, runs), most frequent first; timeouts and errors as their own phase."""
    counts: Counter[tuple[str, str]] = Counter()
    for row in rows:
        if row.get("success"):
            continue
        if row["completed"]:  # COMPLETED, and yet not a success: what it lacked
            counts[("COMPLETED", row.get("shortfalls") or "")] += 1
            continue
        phase = row["aborted_in"] or row["outcome"]
        counts[(phase, (row["reason"] or "").splitlines()[-1][:160] if row["reason"] else "")] += 1
    return [(phase, reason, n) for (phase, reason), n in counts.most_common()]


def pose_estimate_figures(rows: list[dict[str, Any]]) -> tuple[list[dict[str, Any]], int, int]:
    """Target 6 over the runs whose metrics have pose estimates: for each of POSE_TARGETS's figures, how
    many of them meet it, and its median and range over them [m or rad]; then how many runs have all
    three figures and how many of those meet all three."""

    def value(row: dict[str, Any], key: str) -> float | None:
        v = row.get(key)
        return None if v is None or math.isnan(float(v)) else float(v)

    figures = []
    for key, limit in POSE_TARGETS.items():
        values = [v for v in (value(r, key) for r in rows) if v is not None]
        if values:
            within = sum(v <= limit for v in values)
            figures.append(
                {
                    "figure": key,
                    "limit": limit,
                    "runs": len(values),
                    "within": within,
                    "median": statistics.median(values),
                    "low": min(values),
                    "high": max(values),
                }
            )
    complete = [r for r in rows if all(value(r, k) is not None for k in POSE_TARGETS)]
    meeting = sum(all(value(r, k) <= limit for k, limit in POSE_TARGETS.items()) for r in complete)
    return figures, len(complete), meeting
