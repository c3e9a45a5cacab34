"""ROS 2 parameter files (iauv_common.parameter_files): reading, nested <-> dotted names, merging."""

from __future__ import annotations

from pathlib import Path

import pytest
from iauv_common.parameter_files import (
    ParameterFileError,
    flatten,
    load_parameter_file,
    merge,
    package_defaults,
    unflatten,
)


def test_the_parameters_of_the_first_node_entry_are_read(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("/**:\n  ros__parameters:\n    a: {b: 1}\n")
    assert load_parameter_file(path) == {"a": {"b": 1}}


@pytest.mark.parametrize(
    "text, message", [("a: [1", "not valid YAML at line 1"), ("a: 1", "not a ROS 2 parameter file")]
)
def test_a_bad_file_is_named_with_its_problem(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ParameterFileError, match=message) as caught:
        load_parameter_file(path)
    assert str(path) in str(caught.value)


def test_nested_and_dotted_names_round_trip() -> None:
    tree = {"a": {"b": {"c": 1.0}, "d": [1, 2]}, "e": True}
    assert flatten(tree) == {"a.b.c": 1.0, "a.d": [1, 2], "e": True}
    assert unflatten(flatten(tree)) == tree


def test_merge_lays_an_override_over_nested_defaults_without_changing_either() -> None:
    base, override = {"a": {"b": 1, "c": 2}, "d": 3}, {"a": {"c": 20}, "e": 5}
    assert merge(base, override) == {"a": {"b": 1, "c": 20}, "d": 3, "e": 5}
    assert base == {"a": {"b": 1, "c": 2}, "d": 3} and override == {"a": {"c": 20}, "e": 5}


def test_every_package_finds_its_defaults_through_the_ament_index() -> None:
    assert package_defaults("iauv_control", "control")["control_period"] == 0.01
    assert "phases" in package_defaults("iauv_mission", "sequencer")
