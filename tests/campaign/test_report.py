"""The campaign report (iauv_tools.campaign.report): the page's figures against the rows it is drawn
from: the overall rate and its Wilson interval, a cell per setting, the abort reasons, the figures."""

from __future__ import annotations

from pathlib import Path

from iauv_tools.campaign.report import POSE_FIGURE_NAMES, write_campaign_report
from iauv_tools.campaign.results import POSE_TARGETS, write_tables


def rows() -> list[dict]:
    out = []
    for index, (speed, current, completed, success) in enumerate(
        [
            (0.1, "[0.0, 0.0, 0.0]", True, True),
            (0.1, "[0.05, 0.0, 0.0]", True, False),
            (0.25, "[0.0, 0.0, 0.0]", True, True),
            (0.25, "[0.05, 0.0, 0.0]", False, False),
        ]
    ):
        out.append(
            {
                "run_id": f"r{index}",
                "index": index,
                "var_speed": speed,
                "var_current": current,
                "completed": completed,
                "success": success,
                "shortfalls": "" if success else ("not held at the end" if completed else "ended ABORTED"),
                "outcome": "COMPLETED" if completed else "ABORTED",
                "aborted_in": "" if completed else "LIFTING",
                "reason": "" if completed else "grasp slipping",
                "max_x_error": 0.005 * (index + 1),
                "lift_at_end": 0.15 if completed else 0.0,
                "wall_time": 60.0 + index,
                "sim_time": 24.0,
                "host": "here",
                "folder": f"runs/000{index}-r{index}",
                "pose_error_median": 0.004 + 0.001 * index,
                "pose_error_p95": 0.018,
                "pose_angle_error_median": 0.02,
            }
        )
    return out


def test_the_report_gives_the_rate_cells_aborts_and_figures_of_the_rows(tmp_path: Path) -> None:
    write_tables(tmp_path, rows())
    page = write_campaign_report(tmp_path, "test").read_text()
    assert "4 runs, 2 succeeded (3 COMPLETED): success rate 50%, Wilson" in page
    assert "15% – 85%" in page  # wilson_interval(2, 4)
    assert page.count("<td>1/1</td>") == 2 and page.count("<td>0/1</td>") == 2
    assert "<td>LIFTING</td><td>grasp slipping</td><td>1</td>" in page
    assert "<td>COMPLETED</td><td>not held at the end</td><td>1</td>" in page
    assert 'href="runs/0003-r3"' in page
    assert "2 of 4 runs meet all three." in page  # median error 4, 5, 6 and 7 mm against 5 mm
    assert "<td>position error, median</td><td>≤ 5.0 mm</td><td>2/4</td><td>5.5 mm</td><td>4.0 mm – 7.0 mm</td>" in page
    assert set(POSE_FIGURE_NAMES) == set(POSE_TARGETS)
    figures = {p.name for p in (tmp_path / "figures").iterdir()}
    assert {"success_speed_current.png", "x_error_and_lift_per_speed.png", "outcome_by_speed.png"} <= figures
    assert page.count("data:image/png;base64,") == len(figures)


def test_a_campaign_of_cases_shows_the_variable_a_case_leaves_out_as_the_default(tmp_path: Path) -> None:
    table = rows()
    cases = [{"var_mass": 0.9}, {"var_mass": 1.1}, {"var_damping": 1.5}, {"var_damping": 0.7}]
    for row, case in zip(table, cases, strict=True):
        row.update(case)
    write_tables(tmp_path, table)
    page = write_campaign_report(tmp_path, "cases").read_text()
    assert "<td>default</td><td>0.9</td>" in page  # damping left out, mass 0.9
    assert "<td>1.5</td><td>default</td>" in page
    figures = {p.name for p in (tmp_path / "figures").iterdir()}
    assert {"outcome_by_mass.png", "outcome_by_damping.png"} <= figures


def test_a_published_report_goes_with_its_table_and_figures_and_links_no_run_folder(tmp_path: Path) -> None:
    campaign, published = tmp_path / "campaign", tmp_path / "reports" / "test"
    campaign.mkdir()
    write_tables(campaign, rows())
    page = write_campaign_report(campaign, "test", publish=published).read_text()
    assert "4 runs, 2 succeeded" in page and "href=" not in page and "<td>r3</td>" in page
    assert (published / "results.csv").read_text() == (campaign / "results.csv").read_text()
    assert {p.name for p in (published / "figures").iterdir()} >= {"success_speed_current.png"}
    assert not (campaign / "report.html").exists() and not (campaign / "figures").exists()
