"""Campaign results (iauv_tools.campaign.results): Wilson intervals, success per cell, why runs failed,
rows of older campaigns judged again, the Parquet and CSV tables, a published table's rows taken as
finished runs, and a folder's finished runs checked before --resume counts them."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
from iauv_common.validation import ConfigurationError

from iauv_tools.campaign.results import (
    POSE_TARGETS,
    abort_reasons,
    adopt_finished_runs,
    cells,
    check_finished_runs,
    collect_rows,
    pose_estimate_figures,
    read_any_table,
    read_table,
    swept_variables,
    wilson_interval,
    write_tables,
)
from iauv_tools.campaign.run import mission_digest


def row(index: int, speed: float, seed: int, completed: bool, **extra: object) -> dict:
    return {
        "run_id": f"r{index}",
        "index": index,
        "var_speed": speed,
        "var_seed": seed,
        "completed": completed,
        "success": completed,
        "shortfalls": "" if completed else "ended ABORTED",
        "outcome": "COMPLETED" if completed else "ABORTED",
        "aborted_in": "" if completed else "GRASPING",
        "reason": "" if completed else "grasping timed out after 10 s",
        **extra,
    }


@pytest.mark.parametrize(
    ("successes", "runs", "low", "high"),
    [(0, 10, 0.0, 0.2775), (10, 10, 0.7225, 1.0), (5, 10, 0.2366, 0.7634), (20, 24, 0.6415, 0.9332)],
)
def test_wilson_interval_matches_the_textbook_values(successes: int, runs: int, low: float, high: float) -> None:
    assert wilson_interval(successes, runs) == pytest.approx((low, high), abs=1e-4)


def test_wilson_interval_always_holds_the_observed_rate() -> None:
    """Every end on its side of successes / runs, exactly (the report draws the distances as error bars)."""
    for runs in range(1, 301):
        for successes in (0, 1, runs // 2, runs - 1, runs):
            low, high = wilson_interval(successes, runs)
            assert 0.0 <= low <= successes / runs <= high <= 1.0, (successes, runs)


def test_cells_group_the_seeds_of_each_setting_and_abort_reasons_count_by_phase() -> None:
    rows = [row(0, 0.1, 1, True), row(1, 0.1, 2, True), row(2, 0.25, 1, True), row(3, 0.25, 2, False)]
    assert swept_variables(rows) == ["var_seed", "var_speed"]
    table = cells(rows)
    assert [(c["speed"], c["runs"], c["succeeded"]) for c in table] == [(0.1, 2, 2), (0.25, 2, 1)]
    assert table[1]["wilson_low"] == pytest.approx(wilson_interval(1, 2)[0])
    assert abort_reasons(rows) == [("GRASPING", "grasping timed out after 10 s", 1)]


def test_a_completed_run_that_dropped_the_object_is_a_failure_with_what_it_lacked() -> None:
    dropped = row(1, 0.1, 2, True, success=False, shortfalls="not held at the end; lifted -0.5 cm < 5 cm")
    rows = [row(0, 0.1, 1, True), dropped]
    assert [c["succeeded"] for c in cells(rows)] == [1]
    assert abort_reasons(rows) == [("COMPLETED", "not held at the end; lifted -0.5 cm < 5 cm", 1)]


def test_a_row_from_before_success_was_judged_in_the_world_is_judged_from_its_metrics(tmp_path: Path) -> None:
    for index, held in ((0, True), (1, False)):
        folder = tmp_path / "runs" / f"000{index}-r{index}"
        (folder / "mission").mkdir(parents=True)
        old = row(index, 0.25, index, True)
        del old["success"], old["shortfalls"]
        (folder / "result.json").write_text(json.dumps(old))
        grasp = {"held_at_end": held, "lift_at_end": 0.16 if held else -0.005, "within_force_limit": True}
        metrics = {"grasp": grasp, "vehicle": {"min_speed_ratio": 0.97}}
        (folder / "mission" / "metrics.json").write_text(json.dumps(metrics))
    rows = collect_rows(tmp_path)
    assert [r["success"] for r in rows] == [True, False]
    assert rows[1]["shortfalls"] == "not held at the end; lifted -0.5 cm < 5 cm"


def test_tables_hold_every_column_of_every_row(tmp_path: Path) -> None:
    rows = [row(0, 0.1, 1, True, lift_at_end=0.16), row(1, 0.25, 1, False)]
    write_tables(tmp_path, rows)
    back = read_table(tmp_path)
    assert back[0]["lift_at_end"] == 0.16 and back[1]["lift_at_end"] is None
    with open(tmp_path / "results.csv") as file:
        assert [r["run_id"] for r in csv.DictReader(file)] == ["r0", "r1"]


def test_a_published_csv_reads_back_as_the_rows_that_were_written(tmp_path: Path) -> None:
    """Text stays text (empty or a JSON vector), null stays null, floats keep their last digit."""
    rows = [
        row(0, 0.1, 1, True, var_current="[-0.028720353486739507, 0.0]", lift_at_end=0.1 + 0.2, bag=""),
        row(1, 0.25, 1, False, var_current="[0.0, 0.0]", lift_at_end=None, bag="runs/0001-r1/mission/bag"),
    ]
    write_tables(tmp_path, rows)
    assert read_any_table(tmp_path / "results.csv") == rows == read_any_table(tmp_path / "results.parquet")


def campaign_runs() -> list[dict]:
    """Two runs as the campaign's spec expands them (RunSpec.as_dict, the fields adoption reads)."""
    variables = [{"speed": speed, "seed": 1, "current": [0.0, 0.1]} for speed in (0.1, 0.25)]
    config = {"parameters": {"control": {"gripper": {"balance_floor": 0.65}}}}
    return [
        {"run_id": f"r{i}", "index": i, "variables": v, "arguments": ["--speed", str(v["speed"])], "config": config}
        for i, v in enumerate(variables)
    ]


def published_rows() -> list[dict]:
    """The two runs' rows in a published table, the first with its mission digest, the second from
    before it existed; a variable of another case of the campaign (mass) null."""
    digest = mission_digest(campaign_runs()[0])
    rows = [row(i, speed, 1, True, var_current="[0.0, 0.1]", var_mass=None) for i, speed in enumerate((0.1, 0.25))]
    rows[0]["mission_digest"] = digest
    return rows


def test_a_published_tables_runs_count_as_finished_and_a_run_done_here_keeps_its_own_row(tmp_path: Path) -> None:
    own = tmp_path / "runs" / "0001-r1" / "result.json"
    own.parent.mkdir(parents=True)
    own.write_text(json.dumps(row(1, 0.25, 1, False, var_current="[0.0, 0.1]")))
    assert adopt_finished_runs(tmp_path, campaign_runs(), published_rows(), "report/results.csv") == (1, 0)
    adopted, kept = collect_rows(tmp_path)
    expected = {k: v for k, v in published_rows()[0].items() if k != "var_mass"}  # not one of its variables
    assert adopted == expected | {"imported_from": "report/results.csv"}
    assert kept["success"] is False and "imported_from" not in kept
    assert adopt_finished_runs(tmp_path / "elsewhere", campaign_runs(), published_rows(), "t.csv") == (2, 1)


@pytest.mark.parametrize(
    ("field", "value"),
    [("run_id", "r9"), ("index", 1), ("var_speed", 0.2), ("var_current", "[0.1, 0.0]"), ("mission_digest", "0" * 12)],
)
def test_a_row_that_is_not_one_of_the_campaigns_runs_is_refused_and_nothing_is_taken(
    tmp_path: Path, field: str, value: object
) -> None:
    rows = published_rows()
    rows[0][field] = value
    with pytest.raises(ConfigurationError) as refused:
        adopt_finished_runs(tmp_path, campaign_runs(), rows, "report/results.csv")
    assert len(refused.value.problems) == 1 and "report/results.csv" in refused.value.problems[0]
    assert not (tmp_path / "runs").exists()


def test_resume_refuses_a_folder_whose_finished_runs_are_another_campaigns(tmp_path: Path) -> None:
    """check_finished_runs: the folder of a twin spec (same run ids, other settings) is refused, each run
    named; the campaign's own runs pass, those from before mission_digest counted as unchecked."""
    runs = campaign_runs()
    for run, finished in zip(runs, published_rows(), strict=True):
        folder = tmp_path / "runs" / f"{run['index']:04d}-{run['run_id']}"
        folder.mkdir(parents=True)
        (folder / "result.json").write_text(json.dumps(finished))
    assert check_finished_runs(tmp_path, runs) == 1
    twin = [r | {"config": {"parameters": {"control": {"gripper": {"balance_floor": 0.5}}}}} for r in runs]
    with pytest.raises(ConfigurationError) as refused:
        check_finished_runs(tmp_path, twin)
    assert len(refused.value.problems) == 1 and "0000-r0/result.json" in refused.value.problems[0]
    other_speed = [runs[0], runs[1] | {"variables": runs[1]["variables"] | {"speed": 0.2}}]
    with pytest.raises(ConfigurationError) as refused:
        check_finished_runs(tmp_path, other_speed)
    assert "run r1 has other variables" in refused.value.problems[0]


def test_target_6_counts_the_runs_within_each_figure_and_those_within_all_three() -> None:
    """pose_estimate_figures: a run without figures (an old row, or no estimate: NaN) counts in none."""
    rows = [
        {"pose_error_median": 0.004, "pose_error_p95": 0.018, "pose_angle_error_median": math.radians(1.0)},
        {"pose_error_median": 0.006, "pose_error_p95": 0.019, "pose_angle_error_median": math.radians(1.5)},
        {"pose_error_median": 0.003, "pose_error_p95": 0.035, "pose_angle_error_median": math.radians(2.5)},
        {"pose_error_median": float("nan"), "pose_error_p95": float("nan"), "pose_angle_error_median": float("nan")},
        {},
    ]
    figures, runs, meeting = pose_estimate_figures(rows)
    by_name = {f["figure"]: f for f in figures}
    assert set(by_name) == set(POSE_TARGETS)
    assert (by_name["pose_error_median"]["within"], by_name["pose_error_median"]["runs"]) == (2, 3)
    assert by_name["pose_error_median"]["median"] == pytest.approx(0.004)
    assert (by_name["pose_error_p95"]["within"], by_name["pose_error_p95"]["high"]) == (2, 0.035)
    assert by_name["pose_angle_error_median"]["within"] == 2
    assert (runs, meeting) == (3, 1)
    assert pose_estimate_figures([{}]) == ([], 0, 0)
