"""The packages' configurations as tests and benchmarks use them: the shipped parameter files validated by
their schemas, with optional overrides (nested mappings merged over the files)."""

from __future__ import annotations

from typing import Any

from iauv_common.object_model import ObjectModel
from iauv_common.parameter_files import merge, package_defaults
from iauv_common.robot_model import RobotModel
from iauv_common.validation import validated
from iauv_mission.config import SequencerParameters

from iauv_control.config import ControlParameters
from iauv_perception.config import Detector, NavigationParameters, Planner
from iauv_sim.config import Robot, Simulator
from iauv_sim.description.urdf_builder import build_robot_description
from iauv_tools.launch.mission_config import MissionConfig, load_mission_config


def robot_tree(**override: Any) -> dict[str, Any]:
    """iauv_sim's config/iauv.yaml `robot` mapping, with `override` merged over it."""
    return merge(package_defaults("iauv_sim", "iauv")["robot"], override)


def robot(**override: Any) -> Robot:
    return Robot.model_validate(robot_tree(**override))


def simulator(**override: Any) -> Simulator:
    """iauv_sim's config/scenario.yaml."""
    return validated(Simulator, merge(package_defaults("iauv_sim", "scenario"), override))


def object_model(**override: Any) -> ObjectModel:
    return ObjectModel.model_validate(merge(package_defaults("iauv_common", "object")["object"], override))


def control(**override: Any) -> ControlParameters:
    return validated(ControlParameters, merge(package_defaults("iauv_control", "control"), override))


def sequencer(**override: Any) -> SequencerParameters:
    tree = package_defaults("iauv_control", "control") | package_defaults("iauv_mission", "sequencer")
    return validated(SequencerParameters, merge(tree, override))


def navigation(**override: Any) -> NavigationParameters:
    return validated(NavigationParameters, merge(package_defaults("iauv_perception", "navigation"), override))


def planner(**override: Any) -> Planner:
    return Planner.model_validate(merge(package_defaults("iauv_perception", "perception")["planner"], override))


def detector() -> Detector:
    return Detector.model_validate(package_defaults("iauv_perception", "perception")["detector"])


def robot_model(**override: Any) -> RobotModel:
    """The stack's model of the robot: Pinocchio on the URDF the simulator publishes."""
    return RobotModel(build_robot_description(robot(**override)).urdf)


def mission_config(sensors: str = "noisy", speed: float = 0.2, seed: int = 1) -> MissionConfig:
    """What `scripts/iauv mission --sensors SENSORS --speed SPEED --seed SEED` runs with."""
    return load_mission_config(None, sensors, speed, seed, None)
