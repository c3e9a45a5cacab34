"""The mission's configuration: config/mission.yaml, a `--config` file over it, and the parameter files
of every package, merged and checked before anything starts.

Every problem is one line naming its key path: a type or a range (the packages' schemas), an unknown
key at any level (with the nearest known key), a YAML syntax error (with its line), and a value that
two packages must share but do not (the simulator's and the navigation's datum, say).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import yaml
from iauv_common.object_model import ObjectModel
from iauv_common.parameter_files import ParameterFileError, merge, package_defaults, yaml_document
from iauv_common.ros.stack_node import StackNodeConfig
from iauv_common.validation import ConfigurationError, Schema, field, validated
from iauv_mission.config import PhaseSettings, SequencerParameters
from pydantic import BaseModel

from iauv_control.config import ControlParameters
from iauv_perception.config import Detector, NavigationParameters, Planner
from iauv_sim.config import Robot, Simulator
from iauv_tools import environment

DEFAULT_CONFIG = environment.REPO / "config" / "mission.yaml"


class SimulatorFile(Simulator):
    """iauv_sim's scenario.yaml and iauv.yaml."""

    robot: Robot


class ObjectFile(Schema):
    object: ObjectModel


class PerceptionFile(Schema):
    detector: Detector
    planner: Planner


class SequencerFile(Schema):
    participants: list[str] = field("nodes whose readiness makes the stack ready")
    phases: PhaseSettings


@dataclass(frozen=True)
class ParameterFile:
    package: str
    names: tuple[str, ...]  # config/<name>.yaml files of the package, merged
    schema: type[BaseModel]


FILES = {
    "simulator": ParameterFile("iauv_sim", ("scenario", "iauv"), SimulatorFile),
    "object": ParameterFile("iauv_common", ("object",), ObjectFile),
    "navigation": ParameterFile("iauv_perception", ("navigation",), NavigationParameters),
    "perception": ParameterFile("iauv_perception", ("perception",), PerceptionFile),
    "control": ParameterFile("iauv_control", ("control",), ControlParameters),
    "sequencer": ParameterFile("iauv_mission", ("sequencer",), SequencerFile),
    "stack_node": ParameterFile("iauv_common", ("stack_node",), StackNodeConfig),
}
SIMULATOR_FILES = ("simulator", "object")
STACK_FILES = ("object", "navigation", "perception", "control", "sequencer", "stack_node")


class MissionSettings(Schema):
    post_completion_time: float = field("keep going after COMPLETED or ABORTED", "s", ge=0.0)
    wall_timeout: float = field("the whole mission, however slow the machine", "s (wall)", gt=0.0)
    failure_grace: float = field("after a process died, for the others to carry out the safe abort", "s (wall)", ge=0.0)
    startup_timeout: float = field("for the stack to be ready and the first tick to come", "s (wall)", gt=0.0)
    progress_period: float = field("of the progress line", "s (wall)", gt=0.0)
    processes: Literal["composed", "separate"] = field("the stack's nodes in one process, or one each")
    bag_rate: float = field("bag data per second of sim time, for the free-space check", "MB/s", ge=0.0)
    expected_duration: float = field("the longest mission, for the free-space check", "s", ge=0.0)


class Sections(Schema):
    simulator: dict[str, Any] | None = None
    object: dict[str, Any] | None = None
    navigation: dict[str, Any] | None = None
    perception: dict[str, Any] | None = None
    control: dict[str, Any] | None = None
    sequencer: dict[str, Any] | None = None
    stack_node: dict[str, Any] | None = None


class MissionFile(Schema):
    mission: MissionSettings
    ideal_sensors: Sections
    parameters: Sections


class MissionOverride(Schema):
    """A --config file: any part of mission.yaml."""

    mission: dict[str, Any] | None = None
    ideal_sensors: Sections | None = None
    parameters: Sections | None = None


@dataclass(frozen=True)
class MissionConfig:
    mission: MissionSettings
    parameters: dict[str, dict[str, Any]]  # the merged parameters of every file (FILES)
    sources: list[str]  # the files read, for mission.json


def read_yaml(path: Path, what: str) -> Any:
    try:
        return yaml_document(path.read_text())
    except OSError as error:
        raise ConfigurationError([f"{what} {path}: {error.strerror.lower()}"]) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise ConfigurationError(
            [f"{what} {path}: not valid YAML{where}: {getattr(error, 'problem', error)}"]
        ) from None


def load_mission_config(
    path: str | None, sensors: str, speed: float, seed: int, stepping: str | None, external_sim: bool = False
) -> MissionConfig:
    """Defaults, config/mission.yaml, the --config file at `path`, then the command line; raises
    ConfigurationError with every problem. With an external simulator our simulator's parameters are
    not checked against the stack's."""
    base = read_yaml(DEFAULT_CONFIG, "config")
    validated(MissionFile, base, "mission.yaml")
    override: dict[str, Any] = {}
    sources = [str(DEFAULT_CONFIG)]
    if path is not None:
        file = Path(path)
        if not file.is_file():
            raise ConfigurationError([f"--config {path}: no such file"])
        override = read_yaml(file, "--config") or {}
        if not isinstance(override, dict):
            raise ConfigurationError([f"--config {path}: expected a mapping of mission, ideal_sensors, parameters"])
        validated(MissionOverride, override)
        sources.append(str(file.resolve()))
    problems: list[str] = []
    try:
        mission = validated(MissionSettings, merge(base["mission"], override.get("mission") or {}), "mission")
    except ConfigurationError as error:
        problems += error.problems
        mission = None
    ideal = merge(base.get("ideal_sensors") or {}, override.get("ideal_sensors") or {})
    given = merge(base.get("parameters") or {}, override.get("parameters") or {})
    command_line = {
        "simulator": {"seed": seed} | ({"stepping": stepping} if stepping else {}),
        "control": {"reference": {"cruise_speed": speed}},
        "stack_node": {"stepping": stepping} if stepping else {},
    }
    parameters: dict[str, dict[str, Any]] = {}
    for name, spec in FILES.items():
        try:
            defaults: dict[str, Any] = {}
            for file in spec.names:
                defaults = merge(defaults, package_defaults(spec.package, file))
        except ParameterFileError as error:
            problems.append(str(error))
            continue
        tree = merge(defaults, given.get(name) or {})
        if sensors == "ideal":
            tree = merge(tree, ideal.get(name) or {})
        tree = merge(tree, command_line.get(name, {}))
        try:
            validated(spec.schema, tree, f"parameters.{name}")
        except ConfigurationError as error:
            problems += error.problems
        parameters[name] = tree
    if not problems:  # what the sequencer checks across the two files it declares
        try:
            validated(SequencerParameters, merge(parameters["control"], parameters["sequencer"]), "parameters")
        except ConfigurationError as error:
            problems += error.problems
    if problems:
        raise ConfigurationError(problems)
    used = STACK_FILES if external_sim else tuple(FILES)
    problems = consistency_problems(parameters, used)
    if problems:
        raise ConfigurationError(problems)
    return MissionConfig(mission, parameters, sources)


# Values two packages hold, which must agree: (file, key path, file, key path[, what]).
SHARED_VALUES = [
    ("simulator", "sensors.gps.datum_latitude", "navigation", "datum_latitude"),
    ("simulator", "sensors.gps.datum_longitude", "navigation", "datum_longitude"),
    ("simulator", "scenario.initial_depth", "navigation", "world_origin_depth"),
    ("simulator", "robot.water_density", "navigation", "water_density"),
    ("simulator", "robot.gravity", "navigation", "gravity"),
    ("simulator", "robot.gravity", "control", "vehicle.gravity"),
    ("simulator", "sensors.pressure.atmospheric_pressure", "navigation", "atmospheric_pressure"),
    ("simulator", "sensors.imu.rate", "navigation", "imu_rate"),
    ("simulator", "control_period", "control", "control_period"),
    ("simulator", "robot.vehicle.mass", "control", "vehicle.mass"),
    ("simulator", "robot.vehicle.buoyancy_ratio", "control", "vehicle.buoyancy_ratio"),
    ("simulator", "robot.vehicle.centre_of_buoyancy", "control", "vehicle.centre_of_buoyancy"),
    ("simulator", "robot.thrusters.positions", "control", "vehicle.thrusters.positions"),
    ("simulator", "robot.thrusters.directions", "control", "vehicle.thrusters.directions"),
    ("simulator", "robot.thrusters.max_thrust", "control", "vehicle.thrusters.max_thrust"),
    ("simulator", "robot.arm.armature", "control", "arm.armature"),
    ("simulator", "robot.gripper.armature", "control", "gripper.armature"),
    ("simulator", "scenario.arm_rest", "control", "arm.rest"),
]


def value_at(tree: dict[str, Any], path: str) -> Any:
    for part in path.split("."):
        tree = tree[part]
    return tree


def consistency_problems(parameters: dict[str, dict[str, Any]], files: tuple[str, ...] = tuple(FILES)) -> list[str]:
    """One line for each shared value the two files hold differently (only among `files`)."""
    problems = []
    for file_a, key_a, file_b, key_b in SHARED_VALUES:
        if file_a not in files or file_b not in files:
            continue
        a, b = value_at(parameters[file_a], key_a), value_at(parameters[file_b], key_b)
        if a != b:
            problems.append(
                f"parameters.{file_a}.{key_a} ({a!r}) and parameters.{file_b}.{key_b} ({b!r}) must be equal: "
                "the stack's model of the world and the simulator's"
            )
    return problems


def parameter_file(parameters: dict[str, Any]) -> str:
    """A ROS 2 parameter file for every node of a process (`/**`)."""
    return yaml.safe_dump({"/**": {"ros__parameters": copy.deepcopy(parameters)}}, sort_keys=False)
