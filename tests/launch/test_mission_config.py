"""The mission's configuration (iauv_tools.launch.mission_config): the merge order, the sections, the
shared values and the parameter files the processes get."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from iauv_common.parameter_files import load_parameter_file
from iauv_common.validation import ConfigurationError

from iauv_tools.launch.mission_config import FILES, load_mission_config, parameter_file


def config_file(tmp_path: Path, text: str) -> str:
    path = tmp_path / "override.yaml"
    path.write_text(text)
    return str(path)


def test_the_command_line_overrides_the_config_file_which_overrides_the_defaults(tmp_path: Path) -> None:
    override = config_file(
        tmp_path,
        "mission: {post_completion_time: 2.0}\n"
        "parameters:\n"
        "  control: {reference: {cruise_speed: 0.3, acceleration_time: 7.0}}\n"
        "  simulator: {seed: 9}\n",
    )
    config = load_mission_config(override, "noisy", 0.15, 4, "realtime")
    assert config.mission.post_completion_time == 2.0
    assert config.parameters["control"]["reference"]["cruise_speed"] == 0.15  # --speed wins
    assert config.parameters["control"]["reference"]["acceleration_time"] == 7.0
    assert config.parameters["simulator"]["seed"] == 4  # --seed wins
    assert config.parameters["simulator"]["stepping"] == config.parameters["stack_node"]["stepping"] == "realtime"
    assert config.sources[-1] == str(Path(override).resolve())
    assert set(config.parameters) == set(FILES)


def test_ideal_sensors_apply_only_with_sensors_ideal() -> None:
    noisy, ideal = load_mission_config(None, "noisy", 0.2, 1, None), load_mission_config(None, "ideal", 0.2, 1, None)
    assert noisy.parameters["simulator"]["sensors"]["gps"]["horizontal_sigma"] == 1.2
    assert ideal.parameters["simulator"]["sensors"]["gps"]["horizontal_sigma"] == 0.0


def test_every_problem_of_a_file_is_reported_at_once(tmp_path: Path) -> None:
    override = config_file(
        tmp_path, "parameters:\n  control: {control_period: -1.0}\n  sequencer: {phases: {grip_fraction: 2.0}}\n"
    )
    with pytest.raises(ConfigurationError) as caught:
        load_mission_config(override, "noisy", 0.2, 1, None)
    assert len(caught.value.problems) == 2
    assert caught.value.problems[0].startswith("parameters.control.control_period: input should be greater than 0")


def test_a_value_two_packages_share_must_agree_unless_the_simulator_is_external(tmp_path: Path) -> None:
    override = config_file(tmp_path, "parameters: {simulator: {robot: {vehicle: {mass: 150.0}}}}\n")
    with pytest.raises(ConfigurationError, match="parameters.simulator.robot.vehicle.mass \\(150.0\\) and"):
        load_mission_config(override, "noisy", 0.2, 1, None)
    assert load_mission_config(override, "noisy", 0.2, 1, None, external_sim=True)


def test_what_the_sequencer_checks_across_the_control_and_sequencer_files_is_checked_before_the_start(
    tmp_path: Path,
) -> None:
    override = config_file(tmp_path, "parameters: {control: {gripper: {balance_floor: 0.5}}}\n")
    with pytest.raises(ConfigurationError, match="balance_floor \\(0.5\\) must exceed phases.grip_fraction"):
        load_mission_config(override, "noisy", 0.2, 1, None)
    balanced = config_file(tmp_path, "parameters: {control: {gripper: {balance_floor: 0.65}}}\n")
    assert (
        load_mission_config(balanced, "noisy", 0.2, 1, None).parameters["control"]["gripper"]["balance_floor"] == 0.65
    )


def test_the_parameter_file_of_a_process_holds_the_merged_parameters(tmp_path: Path) -> None:
    config = load_mission_config(None, "noisy", 0.2, 1, None)
    path = tmp_path / "control.yaml"
    path.write_text(parameter_file(config.parameters["control"]))
    assert load_parameter_file(path) == config.parameters["control"]
    assert list(yaml.safe_load(path.read_text())) == ["/**"]
