"""A campaign's spec and the runs it stands for. Pure.

A spec (YAML) names a grid, whose every combination is a cell, optionally cases: sets of variables
with one value each, each combined with every cell (one factor at a time: `{mass: 0.9}`, then
`{damping: 1.5}`, ...), and optionally random draws: `count` draws from the given ranges, with a
generator of their own (`draws.seed`), each combined with every cell and case. Each run is written
down in full: its variables, the `scripts/iauv mission` arguments and the `--config` override they
make. The same spec always gives the same runs, in the same order, with the
same ids (so `--resume` knows what is done).

Variables and what they set (the simulator's parameters, docs/parameters.md):
- seed, speed, sensors (`ideal`, `noisy`, or a number: the paper's noise times it, the world noisier
  or quieter than navigation's filter believes), stepping: the mission's own options;
- current [x, y, z] (m/s, world), current_amplitude [x, y, z] and current_period (s): the ocean current
  and its sinusoidal part; current_speed (m/s) with current_direction (rad from world x): a horizontal
  current drawn as magnitude and direction;
- object_offset [dx, dy] (m) and object_yaw (rad): the object moved from its place in the scenario;
- mass, damping, added_mass: the simulated robot's scale against its description (model_error);
  contact_stiffness: the scale of the contact stiffness k_n (and of the LuGre bristles, equal to it).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from iauv_common.parameter_files import merge
from iauv_common.validation import ConfigurationError, Schema, field, validated
from pydantic import Field, model_validator

Range = Annotated[list[float], Field(min_length=2, max_length=2)]
Vector3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Vector2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Sensors = Literal["ideal", "noisy"] | Annotated[float, Field(ge=0.0)]
NonEmpty = {"min_length": 1}


class Grid(Schema):
    """Lists of values; every combination is a cell (a variable left out keeps the mission's default)."""

    seed: Annotated[list[Annotated[int, Field(ge=0)]], Field(**NonEmpty)] | None = None
    speed: Annotated[list[Annotated[float, Field(gt=0.0)]], Field(**NonEmpty)] | None = None
    sensors: Annotated[list[Sensors], Field(**NonEmpty)] | None = None
    stepping: Annotated[list[Literal["lockstep", "realtime"]], Field(**NonEmpty)] | None = None
    current: Annotated[list[Vector3], Field(**NonEmpty)] | None = None
    current_amplitude: Annotated[list[Vector3], Field(**NonEmpty)] | None = None
    current_period: Annotated[list[Annotated[float, Field(ge=0.0)]], Field(**NonEmpty)] | None = None
    object_offset: Annotated[list[Vector2], Field(**NonEmpty)] | None = None
    object_yaw: Annotated[list[float], Field(**NonEmpty)] | None = None
    mass: Annotated[list[Annotated[float, Field(gt=0.0)]], Field(**NonEmpty)] | None = None
    damping: Annotated[list[Annotated[float, Field(ge=0.0)]], Field(**NonEmpty)] | None = None
    added_mass: Annotated[list[Annotated[float, Field(ge=0.0)]], Field(**NonEmpty)] | None = None
    contact_stiffness: Annotated[list[Annotated[float, Field(gt=0.0)]], Field(**NonEmpty)] | None = None


class Draws(Schema):
    """`count` random draws, uniform in each [low, high], from a generator seeded with `seed`."""

    count: int = field("draws, each combined with every cell of the grid", ge=1)
    seed: int = field("of the draws' generator (not the missions' seeds)", ge=0)
    speed: Range | None = None
    current_speed: Range | None = None
    current_direction: Range | None = None
    object_offset_x: Range | None = None
    object_offset_y: Range | None = None
    object_yaw: Range | None = None
    mass: Range | None = None
    damping: Range | None = None
    added_mass: Range | None = None
    contact_stiffness: Range | None = None

    @model_validator(mode="after")
    def _ranges(self) -> Draws:
        problems = [
            f"draws.{name}: low {r[0]} is above high {r[1]}" for name, r in self.ranges().items() if r[0] > r[1]
        ]
        if problems:
            raise ValueError("; ".join(problems))
        if ("current_speed" in self.ranges()) != ("current_direction" in self.ranges()):
            raise ValueError("draws: current_speed and current_direction go together")
        return self

    def ranges(self) -> dict[str, list[float]]:
        return {k: v for k, v in self.__dict__.items() if k not in ("count", "seed") and v is not None}


class CampaignSpec(Schema):
    name: str = Field(..., min_length=1, description="the campaign's name, in its report")
    grid: Grid
    cases: list[dict[str, Any]] | None = Field(
        None, description="sets of variables, one value each, each combined with every cell (checked as the grid's)"
    )
    draws: Draws | None = None
    config: dict[str, Any] | None = Field(None, description="a --config override for every run")
    wall_timeout_factor: float = Field(20.0, gt=0.0, description="a run's wall timeout per second of sim time")
    expected_duration: float = Field(40.0, gt=0.0, description="the longest mission, for the wall timeout [s]")


@dataclass(frozen=True)
class RunSpec:
    """One mission of a campaign, written down in full."""

    run_id: str  # stable: a hash of the variables
    index: int
    variables: dict[str, Any]
    arguments: tuple[str, ...]  # scripts/iauv mission options
    config: dict[str, Any]  # the --config override
    wall_timeout: float  # [s]

    def as_dict(self) -> dict[str, Any]:
        return {
            "run_id": self.run_id,
            "index": self.index,
            "variables": self.variables,
            "arguments": list(self.arguments),
            "config": self.config,
            "wall_timeout": self.wall_timeout,
        }


def load_spec(values: Any, source: str) -> CampaignSpec:
    """The spec, or ConfigurationError with one line per problem, naming the key."""
    if not isinstance(values, dict):
        raise ConfigurationError([f"{source}: expected a mapping with name, grid and optionally draws, config"])
    spec = validated(CampaignSpec, values, "")
    if all(v is None for v in spec.grid.__dict__.values()) and spec.draws is None and not spec.cases:
        raise ConfigurationError(["grid: empty, and no cases or draws: the campaign has no run"])
    problems = [problem for index, case in enumerate(spec.cases or []) for problem in _case_problems(spec, index, case)]
    if problems:
        raise ConfigurationError(problems)
    return spec


def _case_problems(spec: CampaignSpec, index: int, case: dict[str, Any]) -> list[str]:
    """What is wrong with one case: its values checked as one-value lists of the grid, and no variable
    that the grid or the draws also set."""
    where = f"cases.{index}"
    if not case:
        return [f"{where}: empty"]
    try:
        validated(Grid, {name: [value] for name, value in case.items()}, where)
    except ConfigurationError as error:
        return [problem.replace(".0:", ":", 1) for problem in error.problems]
    drawn = set(_draw(spec.draws)[0]) if spec.draws is not None else set()  # the variables a draw sets
    grid = {name for name, values in spec.grid.__dict__.items() if values is not None}
    return [
        f"{where}.{name}: also in the {'grid' if name in grid else 'draws'}" for name in case if name in grid | drawn
    ]


def _draw(draws: Draws) -> list[dict[str, Any]]:
    rng = np.random.default_rng(draws.seed)
    ranges = draws.ranges()
    out = []
    for _ in range(draws.count):
        values = {name: float(rng.uniform(low, high)) for name, (low, high) in sorted(ranges.items())}
        if "object_offset_x" in values or "object_offset_y" in values:
            values["object_offset"] = [values.pop("object_offset_x", 0.0), values.pop("object_offset_y", 0.0)]
        if "current_speed" in values:
            speed, direction = values.pop("current_speed"), values.pop("current_direction")
            values["current"] = [speed * math.cos(direction), speed * math.sin(direction), 0.0]
        out.append(values)
    return out


def _run_id(variables: dict[str, Any]) -> str:
    text = json.dumps(variables, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:10]


def _override(variables: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """The --config override of a run's variables (defaults: the simulator's merged parameters)."""
    scenario: dict[str, Any] = {}
    simulator: dict[str, Any] = {}
    for name in ("current", "current_amplitude", "current_period", "object_yaw"):
        if name in variables:
            scenario[name] = variables[name]
    if "object_offset" in variables:
        x, y = defaults["scenario"]["object_position"]
        scenario["object_position"] = [x + variables["object_offset"][0], y + variables["object_offset"][1]]
    error = {k: variables[k] for k in ("mass", "damping", "added_mass") if k in variables}
    if error:
        scenario["model_error"] = error
    if scenario:
        simulator["scenario"] = scenario
    if "contact_stiffness" in variables:
        contact = defaults["robot"]["contact"]
        scale = variables["contact_stiffness"]
        simulator["robot"] = {
            "contact": {
                "stiffness": contact["stiffness"] * scale,
                "bristle_stiffness": contact["bristle_stiffness"] * scale,
            }
        }
    if isinstance(variables.get("sensors"), float):
        simulator["sensors"] = _scaled_sigmas(defaults["sensors"], variables["sensors"])
    return {"parameters": {"simulator": simulator}} if simulator else {}


def _scaled_sigmas(tree: dict[str, Any], scale: float) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            scaled = _scaled_sigmas(value, scale)
            if scaled:
                out[key] = scaled
        elif key.endswith("_sigma") and isinstance(value, int | float):
            out[key] = value * scale
    return out


def expand(spec: CampaignSpec, simulator_defaults: dict[str, Any]) -> list[RunSpec]:
    """Every run of the spec: each cell of the grid times each case times each draw."""
    grid = {k: v for k, v in spec.grid.__dict__.items() if v is not None}
    names = sorted(grid)
    cells = [dict(zip(names, values, strict=True)) for values in itertools.product(*(grid[n] for n in names))]
    cases = spec.cases or [{}]
    draws = _draw(spec.draws) if spec.draws is not None else [{}]
    timeout = spec.wall_timeout_factor * spec.expected_duration
    given = ((spec.config or {}).get("parameters") or {}).get("simulator") or {}
    defaults = merge(simulator_defaults, given)
    runs = []
    for index, (cell, case, drawn) in enumerate(itertools.product(cells, cases, draws)):
        variables = {**cell, **case, **drawn}
        if "speed" in cell and "speed" in drawn:
            raise ConfigurationError(["speed: in both grid and draws"])
        arguments: list[str] = []
        for name in ("seed", "speed", "stepping"):
            if name in variables:
                arguments += [f"--{name}", str(variables[name])]
        sensors = variables.get("sensors")
        if sensors is not None:
            arguments += ["--sensors", sensors if isinstance(sensors, str) else "noisy"]
        config = merge(spec.config or {}, _override(variables, defaults))
        runs.append(RunSpec(_run_id(variables), index, variables, tuple(arguments), config, timeout))
    ids = [r.run_id for r in runs]
    if len(set(ids)) != len(ids):
        raise ConfigurationError(["grid/cases/draws: two runs have the same variables (a value repeated?)"])
    return runs


def select_runs(runs: list[RunSpec], only: list[str]) -> list[RunSpec]:
    """The runs whose variables match the NAME=VALUE terms of `only` (VALUE read as YAML: 0.3, noisy,
    [0.1, 0]): each NAME named, with one of the values given for it (`speed=0.3 speed=0.35 seed=1`: seed
    1 at either speed), so that part of a campaign can go first: their ids and folders are the full
    campaign's, and a later --resume of the whole spec keeps them. ConfigurationError names an unknown
    variable or a value no run has."""
    problems: list[str] = []
    wanted: dict[str, list[object]] = {}
    for term in only:
        name, sign, text = term.partition("=")
        if not sign or not name:
            problems.append(f"--only {term}: expected NAME=VALUE")
            continue
        value = yaml.safe_load(text)
        present = [r.variables[name] for r in runs if name in r.variables]
        if not present:
            known = sorted({k for r in runs for k in r.variables})
            problems.append(f"--only {term}: no run has the variable {name} (they have {', '.join(known)})")
        elif value not in present:
            values = sorted({json.dumps(v) for v in present})
            problems.append(f"--only {term}: no run has {name} = {text} (it takes {', '.join(values)})")
        wanted.setdefault(name, []).append(value)
    if problems:
        raise ConfigurationError(problems)
    return [r for r in runs if all(r.variables.get(name) in values for name, values in wanted.items())]
