"""Every value two packages hold is the same in the shipped files (iauv_tools.launch.mission_config's
SHARED_VALUES, which a mission also checks before it starts), and the values the stack takes from
robot_description instead agree with the robot the simulator builds."""

from __future__ import annotations

import numpy as np
import pytest
from iauv_common import contract
from iauv_common.parameter_files import merge, package_defaults

from iauv_tools.launch.mission_config import FILES, SHARED_VALUES, consistency_problems, value_at
from tests.support import configuration


def shipped() -> dict[str, dict]:
    parameters = {}
    for name, spec in FILES.items():
        tree: dict = {}
        for file in spec.names:
            tree = merge(tree, package_defaults(spec.package, file))
        parameters[name] = tree
    return parameters


@pytest.mark.parametrize("shared", SHARED_VALUES, ids=lambda s: f"{s[0]}.{s[1]}={s[2]}.{s[3]}")
def test_each_shared_value_is_the_same_in_both_files(shared: tuple[str, str, str, str]) -> None:
    parameters = shipped()
    file_a, key_a, file_b, key_b = shared
    assert value_at(parameters[file_a], key_a) == value_at(parameters[file_b], key_b)


def test_a_differing_value_is_named_with_both_key_paths() -> None:
    parameters = shipped()
    parameters["control"] = merge(parameters["control"], {"vehicle": {"mass": 123.0}})
    problems = consistency_problems(parameters)
    assert len(problems) == 1
    assert "parameters.simulator.robot.vehicle.mass" in problems[0] and "parameters.control.vehicle.mass" in problems[0]


def test_the_stack_reads_the_sensor_positions_from_the_description_the_simulator_publishes() -> None:
    robot = configuration.robot()
    model = configuration.robot_model()
    for frame, position in (
        (contract.IMU_FRAME, robot.sensors.imu_position),
        (contract.DVL_FRAME, robot.sensors.dvl_position),
        (contract.PRESSURE_FRAME, robot.sensors.pressure_position),
        (contract.GPS_FRAME, robot.sensors.gps_position),
    ):
        assert np.allclose(model.sensor_positions[frame], position), frame


def test_the_drive_limits_and_fingertips_the_controllers_use_are_the_simulators() -> None:
    robot = configuration.robot()
    model = configuration.robot_model()
    assert model.fingertip_radius == pytest.approx(robot.gripper.fingertip_radius)
    assert np.allclose(model.arm_effort_limit, robot.arm.effort_limit)
    assert model.finger_effort_limit == pytest.approx(robot.gripper.effort_limit)


def test_the_ideal_sensor_overrides_name_keys_that_exist() -> None:
    """mission.yaml's ideal_sensors are validated with the files they override (a misspelt key is an error)."""
    config = configuration.mission_config("ideal")
    assert value_at(config.parameters["simulator"], "sensors.gps.horizontal_sigma") == 0.0
    assert value_at(config.parameters["navigation"], "gps_sigma") < value_at(shipped()["navigation"], "gps_sigma")
