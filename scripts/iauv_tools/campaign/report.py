"""`scripts/iauv campaign-report DIR [--publish DEST]`: the report of a campaign from its results.parquet.

A self-contained report.html (figures embedded) beside the PNGs in DIR/figures: success rate per
cell with its Wilson 95% interval, abort reasons by the phase they came in, the slowest and the worst
runs with links to their folders, and figures: success over speed x current (heat map), the
distributions of the max x-error and of the lift per speed, and the outcome over each swept variable.
With --publish the report goes to DEST instead (a repository's campaigns/reports/NAME): report.html,
figures/ and results.csv, the runs named without links, since their folders stay behind in DIR.
"""

from __future__ import annotations

import base64
import html
import json
import math
import shutil
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from iauv_common.atomic_files import write_text_atomically

from iauv_tools.campaign.results import (
    abort_reasons,
    cells,
    pose_estimate_figures,
    read_table,
    swept_variables,
    wilson_interval,
)
from iauv_tools.campaign.success import LIFTED_HEIGHT, MIN_SPEED_RATIO
from iauv_tools.cli import build_parser


def _current_magnitude(row: dict[str, Any]) -> float:
    value = row.get("var_current")
    return math.hypot(*json.loads(value)) if isinstance(value, str) else 0.0


def _save(figure: plt.Figure, path: Path) -> Path:
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def figure_heat_map(rows: list[dict[str, Any]], path: Path) -> Path:
    """Success rate over speed x current magnitude."""
    speeds = sorted({r.get("var_speed") for r in rows if r.get("var_speed") is not None}) or [None]
    currents = sorted({round(_current_magnitude(r), 4) for r in rows})
    grid = [[float("nan")] * len(speeds) for _ in currents]
    labels = [[""] * len(speeds) for _ in currents]
    for i, current in enumerate(currents):
        for j, speed in enumerate(speeds):
            members = [r for r in rows if r.get("var_speed") == speed and round(_current_magnitude(r), 4) == current]
            if members:
                done = sum(bool(r.get("success")) for r in members)
                grid[i][j] = done / len(members)
                labels[i][j] = f"{done}/{len(members)}"
    figure, axes = plt.subplots(figsize=(1.6 + 1.3 * len(speeds), 1.4 + 0.8 * len(currents)))
    image = axes.imshow(grid, vmin=0.0, vmax=1.0, cmap="RdYlGn", origin="lower", aspect="auto")
    for i in range(len(currents)):
        for j in range(len(speeds)):
            axes.text(j, i, labels[i][j], ha="center", va="center")
    axes.set_xticks(range(len(speeds)), [str(s) for s in speeds])
    axes.set_yticks(range(len(currents)), [f"{c:g}" for c in currents])
    axes.set_xlabel("speed [m/s]")
    axes.set_ylabel("current [m/s]")
    axes.set_title("success rate")
    figure.colorbar(image, ax=axes)
    return _save(figure, path)


def figure_distributions(rows: list[dict[str, Any]], path: Path) -> Path:
    """Max x-error and lift at the end, per speed."""
    speeds = sorted({r.get("var_speed") for r in rows}, key=lambda s: (s is None, s))
    figure, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6))
    for axes, key, unit, title in (
        (left, "max_x_error", 100.0, "max x-error [cm]"),
        (right, "lift_at_end", 100.0, "lift at the end [cm]"),
    ):
        data = [[r[key] * unit for r in rows if r.get("var_speed") == s and r.get(key) is not None] for s in speeds]
        axes.boxplot([d or [float("nan")] for d in data], tick_labels=[str(s) for s in speeds])
        axes.set_xlabel("speed [m/s]")
        axes.set_title(title)
    return _save(figure, path)


def figure_outcome_by_variable(rows: list[dict[str, Any]], variable: str, path: Path) -> Path:
    """Success rate with its Wilson interval for each value of one swept variable."""
    groups: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        groups[json.dumps(row.get(variable))].append(row)
    # runs of other cases leave the variable out (None, "default"): first, then strings after numbers
    keys = sorted(groups, key=lambda k: (json.loads(k) is not None, isinstance(json.loads(k), str), json.loads(k)))
    rates, lows, highs = [], [], []
    for key in keys:
        done, n = sum(bool(r.get("success")) for r in groups[key]), len(groups[key])
        low, high = wilson_interval(done, n)
        rates.append(done / n)
        lows.append(done / n - low)
        highs.append(high - done / n)
    figure, axes = plt.subplots(figsize=(1.5 + 0.9 * len(keys), 3.2))
    axes.bar(range(len(keys)), rates, yerr=[lows, highs], capsize=4, color="tab:blue")
    axes.set_xticks(range(len(keys)), [_value_text(json.loads(k)) for k in keys])
    axes.set_ylim(0, 1.05)
    axes.set_xlabel(variable.removeprefix("var_"))
    axes.set_ylabel("success rate (Wilson 95%)")
    return _save(figure, path)


def _value_text(value: Any) -> str:
    """A variable's value as a cell or a tick shows it; a run that leaves it out (another case) has the
    mission's default."""
    if value is None:
        return "default"
    return value if isinstance(value, str) else json.dumps(value)


def _table(header: list[str], body: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    rows = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in body)
    return f"<table><tr>{head}</tr>{rows}</table>"


def _number(value: Any, scale: float = 1.0, digits: int = 2) -> str:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value * scale:.{digits}f}"


POSE_FIGURE_NAMES = {
    "pose_error_median": "position error, median",
    "pose_error_p95": "position error, 95th percentile",
    "pose_angle_error_median": "rotation error, median",
}


def _pose_value(figure: str, value: float) -> str:
    """A pose figure in mm or degrees."""
    return f"{math.degrees(value):.2f}°" if "angle" in figure else f"{1000 * value:.1f} mm"


def _embed(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    image = f'<img src="data:image/png;base64,{data}" alt="{path.stem}">'
    return f"<figure>{image}<figcaption>{path.name}</figcaption></figure>"


def write_campaign_report(out: Path, name: str | None = None, publish: Path | None = None) -> Path:
    """The report of the campaign folder `out`, written there, or into `publish` with results.csv and
    without links to the run folders."""
    rows = read_table(out)
    if not rows:
        raise ValueError(f"{out}: no runs in results.parquet")
    into = publish or out
    figures = into / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    pngs = [figure_heat_map(rows, figures / "success_speed_current.png")]
    pngs.append(figure_distributions(rows, figures / "x_error_and_lift_per_speed.png"))
    for variable in swept_variables(rows):
        pngs.append(figure_outcome_by_variable(rows, variable, figures / f"outcome_by_{variable[4:]}.png"))
    table = cells(rows)
    keys = [k for k in table[0] if k not in ("runs", "succeeded", "success_rate", "wilson_low", "wilson_high")]
    done = sum(bool(r.get("success")) for r in rows)
    completed = sum(bool(r["completed"]) for r in rows)
    low, high = wilson_interval(done, len(rows))
    cell_rows = [
        [html.escape(_value_text(c[k])) for k in keys]
        + [
            f"{c['succeeded']}/{c['runs']}",
            f"{c['success_rate']:.0%}",
            f"{c['wilson_low']:.0%} – {c['wilson_high']:.0%}",
        ]
        for c in table
    ]
    aborts = [[html.escape(p), html.escape(r), str(n)] for p, r, n in abort_reasons(rows)]
    pose_figures, pose_runs, pose_meeting = pose_estimate_figures(rows)
    pose_rows = [
        [
            POSE_FIGURE_NAMES[f["figure"]],
            f"≤ {_pose_value(f['figure'], f['limit'])}",
            f"{f['within']}/{f['runs']}",
            _pose_value(f["figure"], f["median"]),
            f"{_pose_value(f['figure'], f['low'])} – {_pose_value(f['figure'], f['high'])}",
        ]
        for f in pose_figures
    ]
    pose_section = (
        f"<p>{pose_meeting} of {pose_runs} runs meet all three.</p>"
        + _table(["over a run's estimates", "target", "runs within", "median over the runs", "range"], pose_rows)
        if pose_rows
        else "<p>no pose estimate figures in these runs' results</p>"
    )

    def link(row: dict[str, Any]) -> str:
        if publish is not None:
            return html.escape(row["run_id"])
        return f'<a href="{html.escape(row["folder"])}">{html.escape(row["run_id"])}</a>'

    slowest = sorted(rows, key=lambda r: -(r["wall_time"] or 0.0))[:5]
    worst = sorted((r for r in rows if r.get("max_x_error") is not None), key=lambda r: -r["max_x_error"])[:5]
    run_header = ["run", "outcome", "x-error max [cm]", "lift [cm]", "wall [s]", "sim [s]", "host"]

    def run_cells(r: dict[str, Any]) -> list[str]:
        return [
            link(r),
            html.escape(r["outcome"]),
            _number(r.get("max_x_error"), 100.0),
            _number(r.get("lift_at_end"), 100.0, 1),
            _number(r.get("wall_time"), 1.0, 0),
            _number(r.get("sim_time"), 1.0, 1),
            html.escape(str(r.get("host"))),
        ]

    title = html.escape(name or out.name)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>Campaign {title}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}}img{{max-width:100%}}</style></head><body>
<h1>Campaign {title}</h1>
<p>{len(rows)} runs, {done} succeeded ({completed} COMPLETED): success rate {done / len(rows):.0%}, Wilson
95% interval {low:.0%} – {high:.0%} (with 95% confidence the success rate is at least {low:.0%}). Success is
judged in the world: COMPLETED, the object held at the end and lifted at least
{100 * LIFTED_HEIGHT:.0f} cm, the forward speed never below {MIN_SPEED_RATIO:.0%} of cruise, the
fingertip forces within their limit.</p>
<h2>Success per cell</h2>{_table(keys + ["succeeded", "rate", "Wilson 95%"], cell_rows)}
<h2>Pose estimates against the truth (issue 15, target 6)</h2>{pose_section}
<h2>Why runs failed, by phase</h2>{_table(["phase", "reason", "runs"], aborts) if aborts else "<p>none</p>"}
<h2>Slowest runs</h2>{_table(run_header, [run_cells(r) for r in slowest])}
<h2>Worst runs (max x-error)</h2>{_table(run_header, [run_cells(r) for r in worst])}
<h2>Figures</h2>{"".join(_embed(p) for p in pngs)}
</body></html>"""
    path = into / "report.html"
    write_text_atomically(path, page)
    if publish is not None:
        shutil.copyfile(out / "results.csv", publish / "results.csv")
    return path


def main(argv: list[str]) -> int:
    arguments = build_parser().parse_args(["campaign-report", *argv])
    directory = Path(arguments.directory)
    if not (directory / "results.parquet").is_file():
        print(f"scripts/iauv campaign-report: error: {directory} has no results.parquet", file=sys.stderr)
        return 2
    spec = directory / "campaign.json"
    name = json.loads(spec.read_text())["name"] if spec.is_file() else None
    print(write_campaign_report(directory, name, Path(arguments.publish) if arguments.publish else None))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
