"""ROS 2 parameter files (iauv_common.parameter_files): reading, nested <-> dotted names, merging."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from iauv_common.parameter_files import (
    SAFE_LOADER,
    ParameterFileError,
    flatten,
    load_parameter_file,
    merge,
    package_defaults,
    unflatten,
    yaml_document,
)

from iauv_tools.environment import REPO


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


def test_the_yaml_reader_is_libyamls_and_reads_every_configuration_as_yaml_safe_load_does() -> None:
    assert SAFE_LOADER is yaml.CSafeLoader  # the pinned PyYAML wheel carries libyaml
    files = [*REPO.glob("ros_ws/src/*/config/*.yaml"), *REPO.glob("config/*.yaml"), *REPO.glob("campaigns/*.yaml")]
    assert len(files) > 10
    for path in files:
        text = path.read_text()
        assert yaml_document(text) == yaml.safe_load(text), path
    tricky = "a: 1e-3\nb: 0x10\nc: .inf\nd: ~\ne: 2026-12-25\nf: yes\ng: '007'\nh: !!str 1.5\n"
    assert yaml_document(tricky) == yaml.safe_load(tricky)
    with pytest.raises(yaml.YAMLError) as caught:
        yaml_document("a: [1")
    assert (caught.value.problem_mark.line, caught.value.problem_mark.column) == (0, 5)  # line 1, column 6
    with pytest.raises(yaml.constructor.ConstructorError):
        yaml_document("!!python/object/apply:os.system ['true']")  # a safe loader builds no Python objects
