"""Campaign specs (iauv_tools.campaign.spec): the runs a spec stands for, always the same ones, the
--config each run makes, and one line per problem naming the key."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from iauv_common.parameter_files import package_defaults
from iauv_common.validation import ConfigurationError

from iauv_tools.campaign.spec import expand, load_spec, select_runs
from iauv_tools.environment import REPO
from tests.support.configuration import control, object_model, simulator

DEFAULTS = package_defaults("iauv_sim", "scenario") | package_defaults("iauv_sim", "iauv")
PAPER = {"name": "paper", "grid": {"speed": [0.1, 0.2, 0.25], "sensors": ["ideal", "noisy"], "seed": [1, 2, 3, 4]}}


def test_a_grid_gives_every_combination_once_with_stable_ids_and_full_arguments() -> None:
    runs = expand(load_spec(PAPER, "paper.yaml"), DEFAULTS)
    assert len(runs) == 24
    assert len({r.run_id for r in runs}) == 24
    assert [r.run_id for r in expand(load_spec(PAPER, "paper.yaml"), DEFAULTS)] == [r.run_id for r in runs]
    first = runs[0]
    assert first.variables == {"seed": 1, "sensors": "ideal", "speed": 0.1}
    assert first.arguments == ("--seed", "1", "--speed", "0.1", "--sensors", "ideal")
    assert first.config == {}


def test_draws_are_reproducible_and_a_drawn_current_has_its_magnitude_and_direction() -> None:
    spec = {
        "name": "r",
        "grid": {"seed": [1, 2]},
        "draws": {"count": 3, "seed": 5, "current_speed": [0.05, 0.1], "current_direction": [0.0, 6.28]},
    }
    runs = expand(load_spec(spec, "r.yaml"), DEFAULTS)
    assert len(runs) == 6
    again = expand(load_spec(spec, "r.yaml"), DEFAULTS)
    assert [r.variables for r in runs] == [r.variables for r in again]
    for run in runs:
        current = run.config["parameters"]["simulator"]["scenario"]["current"]
        assert 0.05 <= math.hypot(*current) <= 0.1 and current[2] == 0.0
    other = dict(spec, draws=dict(spec["draws"], seed=6))
    assert [r.variables for r in expand(load_spec(other, "r.yaml"), DEFAULTS)] != [r.variables for r in runs]


def test_variables_set_the_simulators_parameters_from_its_defaults() -> None:
    spec = {
        "name": "m",
        "grid": {"object_offset": [[0.1, -0.05]], "contact_stiffness": [2.0], "mass": [1.1], "sensors": [2.0]},
        "config": {"mission": {"post_completion_time": 1.0}},
    }
    (run,) = expand(load_spec(spec, "m.yaml"), DEFAULTS)
    simulator = run.config["parameters"]["simulator"]
    x, y = DEFAULTS["scenario"]["object_position"]
    assert simulator["scenario"]["object_position"] == pytest.approx([x + 0.1, y - 0.05])
    assert simulator["scenario"]["model_error"] == {"mass": 1.1}
    contact = DEFAULTS["robot"]["contact"]
    assert simulator["robot"]["contact"]["stiffness"] == 2.0 * contact["stiffness"]
    assert simulator["robot"]["contact"]["bristle_stiffness"] == 2.0 * contact["bristle_stiffness"]
    gps = DEFAULTS["sensors"]["gps"]
    assert simulator["sensors"]["gps"]["horizontal_sigma"] == 2.0 * gps["horizontal_sigma"]
    assert "rate" not in simulator["sensors"]["gps"]
    assert run.arguments[-2:] == ("--sensors", "noisy")
    assert run.config["mission"] == {"post_completion_time": 1.0}


def test_cases_vary_one_variable_at_a_time_over_every_cell() -> None:
    spec = {
        "name": "one at a time",
        "grid": {"seed": [1, 2], "speed": [0.25]},
        "cases": [{"mass": 0.9}, {"damping": 1.5}, {"added_mass": 1.2, "contact_stiffness": 20.0}],
    }
    runs = expand(load_spec(spec, "o.yaml"), DEFAULTS)
    assert [r.variables for r in runs[:3]] == [
        {"seed": 1, "speed": 0.25, "mass": 0.9},
        {"seed": 1, "speed": 0.25, "damping": 1.5},
        {"seed": 1, "speed": 0.25, "added_mass": 1.2, "contact_stiffness": 20.0},
    ]
    assert len(runs) == 6 and runs[3].variables["seed"] == 2
    errors = [r.config["parameters"]["simulator"]["scenario"]["model_error"] for r in runs[:2]]
    assert errors == [{"mass": 0.9}, {"damping": 1.5}]
    assert runs[2].config["parameters"]["simulator"]["robot"]["contact"]["stiffness"] == pytest.approx(
        20.0 * DEFAULTS["robot"]["contact"]["stiffness"]
    )


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ({"name": "x", "grid": {"sped": [0.1]}}, "grid.sped: unknown key; did you mean speed?"),
        ({"name": "x", "grid": {"speed": ["fast"]}}, "grid.speed.0: input should be a valid number"),
        ({"name": "x", "grid": {"speed": []}}, "grid.speed: list should have at least 1 item"),
        ({"name": "x", "grid": {}}, "grid: empty, and no cases or draws: the campaign has no run"),
        ({"name": "x", "grid": {"seed": [1]}, "cases": [{"mas": 0.9}]}, "cases.0.mas: unknown key; did you mean mass?"),
        (
            {"name": "x", "grid": {"seed": [1]}, "cases": [{"mass": -1.0}]},
            "cases.0.mass: input should be greater than 0",
        ),
        ({"name": "x", "grid": {"seed": [1]}, "cases": [{}]}, "cases.0: empty"),
        ({"name": "x", "grid": {"mass": [1.1]}, "cases": [{"mass": 0.9}]}, "cases.0.mass: also in the grid"),
        (
            {
                "name": "x",
                "grid": {"seed": [1]},
                "cases": [{"damping": 2.0}, {"object_offset": [0.1, 0.0]}],
                "draws": {"count": 2, "seed": 1, "object_offset_x": [0.0, 0.1]},
            },
            "cases.1.object_offset: also in the draws",
        ),
        ({"name": "x", "grid": {"speed": [0.1, 0.1]}}, "two runs have the same variables"),
        (
            {"name": "x", "grid": {"seed": [1]}, "draws": {"count": 2, "seed": 1, "mass": [2.0, 1.0]}},
            "low 2.0 is above",
        ),
        ({"grid": {"seed": [1]}}, "name: missing"),
    ],
)
def test_a_bad_spec_gives_one_line_naming_the_key(spec: dict, message: str) -> None:
    with pytest.raises(ConfigurationError) as raised:
        expand(load_spec(spec, "bad.yaml"), DEFAULTS)
    assert any(message in p for p in raised.value.problems), raised.value.problems


@pytest.mark.parametrize("path", sorted((REPO / "campaigns").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_campaign_is_valid_and_says_how_many_runs(path: Path) -> None:
    runs = expand(load_spec(yaml.safe_load(path.read_text()), path.name), DEFAULTS)
    assert runs and len({r.run_id for r in runs}) == len(runs)
    stated = re.search(r"(\d+) missions", path.read_text())
    assert stated is None or int(stated.group(1)) == len(runs), f"{path.name} says {stated.group(0)}"


def test_only_selects_the_runs_with_the_values_given_and_names_a_bad_selection() -> None:
    runs = expand(load_spec(PAPER, "paper.yaml"), DEFAULTS)
    fast_noisy = select_runs(runs, ["speed=0.25", "sensors=noisy"])
    assert [r.variables["seed"] for r in fast_noisy] == [1, 2, 3, 4]
    assert all(r.variables["speed"] == 0.25 and r.variables["sensors"] == "noisy" for r in fast_noisy)
    assert {r.run_id for r in fast_noisy} <= {r.run_id for r in runs}  # the full campaign's ids and folders
    assert select_runs(runs, []) == runs
    either_speed = select_runs(runs, ["speed=0.1", "speed=0.25", "seed=2"])  # values of one name: either
    assert sorted((r.variables["speed"], r.variables["sensors"]) for r in either_speed) == [
        (0.1, "ideal"),
        (0.1, "noisy"),
        (0.25, "ideal"),
        (0.25, "noisy"),
    ]
    assert all(r.variables["seed"] == 2 for r in either_speed)
    with pytest.raises(ConfigurationError) as error:
        select_runs(runs, ["speed=0.3", "current=0", "seed"])
    assert error.value.problems == [
        "--only speed=0.3: no run has speed = 0.3 (it takes 0.1, 0.2, 0.25)",
        "--only current=0: no run has the variable current (they have seed, sensors, speed)",
        "--only seed: expected NAME=VALUE",
    ]


# The campaigns whose reports ran at the paper's speeds before the grip's balance and the 2 Hz joints
# became the defaults there (782a2f8), and what they ran with instead.
EVEN_GRIP_AND_1_5_HZ = {"gripper": {"balance_floor": 1.0}, "arm": {"joint_bandwidth": 1.5}}
BALANCE_AND_1_5_HZ = {"gripper": {"balance_floor": 0.65}, "arm": {"joint_bandwidth": 1.5}}
PINNED_BEFORE_THE_DEFAULTS = {
    **dict.fromkeys(
        [
            "reliability.yaml",
            "model.yaml",
            "model_one_at_a_time.yaml",
            "perception.yaml",
            "latency.yaml",
            "eyes.yaml",
            "eyes_spread.yaml",
            "eyes_spread_1280x960.yaml",
        ],
        EVEN_GRIP_AND_1_5_HZ,
    ),
    **dict.fromkeys(["reliability_balanced.yaml", "perception_balanced.yaml"], BALANCE_AND_1_5_HZ),
}


@pytest.mark.parametrize("spec", sorted(PINNED_BEFORE_THE_DEFAULTS))
def test_a_campaign_whose_report_ran_before_todays_defaults_pins_the_settings_it_ran_with(spec: str) -> None:
    """So that `scripts/iauv campaign campaigns/SPEC` still reproduces its report: its run's control
    settings are those the report's runs had (the README, "Campaigns"), not today's defaults."""
    control_settings = yaml.safe_load((REPO / "campaigns" / spec).read_text())["config"]["parameters"]["control"]
    assert control_settings == PINNED_BEFORE_THE_DEFAULTS[spec]
    today = control()
    assert (today.arm.joint_bandwidth, today.gripper.balance_floor) == (2.0, 0.65)


@pytest.mark.parametrize(
    ("plain_spec", "balanced_spec", "block"),
    [
        ("perception.yaml", "perception_balanced.yaml", "gripper"),
        ("reliability.yaml", "reliability_balanced.yaml", "gripper"),
        ("speed_fast_arm.yaml", "speed_fast_arm_balanced.yaml", "above_design_speed"),  # at 0.4 m/s
    ],
)
def test_a_balanced_campaign_runs_its_plain_campaigns_missions_with_the_balance_only(
    plain_spec: str, balanced_spec: str, block: str
) -> None:
    """Each *_balanced.yaml copies its plain campaign's runs so that the two compare run by run: the
    balance floor set (in control's `block`, the one that applies at the campaign's speeds) is the only
    difference."""
    plain, balanced = (yaml.safe_load((REPO / "campaigns" / n).read_text()) for n in (plain_spec, balanced_spec))
    assert balanced["grid"] == plain["grid"] and balanced.get("draws") == plain.get("draws")
    expected = copy.deepcopy(plain.get("config", {}))
    settings = expected.setdefault("parameters", {}).setdefault("control", {}).setdefault(block, {})
    assert settings.get("balance_floor", 1.0) == 1.0
    settings["balance_floor"] = 0.65
    assert balanced["config"] == expected


@pytest.mark.parametrize(
    ("plain_spec", "faster_spec"),
    [
        ("perception.yaml", "perception_balanced_2hz.yaml"),
        ("reliability.yaml", "reliability_balanced_2hz.yaml"),
        ("latency.yaml", "latency_balanced_2hz.yaml"),
        ("model_one_at_a_time.yaml", "model_one_at_a_time_balanced_2hz.yaml"),
        ("eyes_spread_1280x960.yaml", "eyes_spread_1280x960_balanced_2hz.yaml"),
    ],
)
def test_a_2hz_campaign_runs_its_plain_campaigns_missions_with_the_balance_and_faster_joints_only(
    plain_spec: str, faster_spec: str
) -> None:
    """Each *_balanced_2hz.yaml copies its plain campaign's runs with the settings that meet target 4,
    the defaults now: the grip's balance (floor 0.65) and the joint PIDs at 2 Hz, where the plain one
    pins the paper's even grip and the 1.5 Hz joints it ran with; that is the only difference."""
    plain, faster = (yaml.safe_load((REPO / "campaigns" / n).read_text()) for n in (plain_spec, faster_spec))
    assert faster["grid"] == plain["grid"] and faster.get("draws") == plain.get("draws")
    assert faster.get("cases") == plain.get("cases")
    expected = copy.deepcopy(plain["config"])
    settings = expected["parameters"]["control"]
    assert settings["gripper"] == {"balance_floor": 1.0} and settings["arm"] == {"joint_bandwidth": 1.5}
    settings["gripper"] = {"balance_floor": 0.65}
    settings["arm"] = {"joint_bandwidth": 2.0}
    assert faster["config"] == expected
    assert control().arm.joint_bandwidth == 2.0 and control().gripper.balance_floor == 0.65  # the defaults


def test_the_payload_campaign_runs_the_2hz_reliability_campaigns_missions_with_the_payload_feedforward_only() -> None:
    """campaigns/reliability_balanced_2hz_payload.yaml is reliability_balanced_2hz.yaml with
    vehicle.payload_feedforward on, which is off by default."""
    faster, payload = (
        yaml.safe_load((REPO / "campaigns" / n).read_text())
        for n in ("reliability_balanced_2hz.yaml", "reliability_balanced_2hz_payload.yaml")
    )
    assert payload["grid"] == faster["grid"] and payload.get("draws") == faster.get("draws")
    expected = copy.deepcopy(faster["config"])
    assert "vehicle" not in expected["parameters"]["control"]
    expected["parameters"]["control"]["vehicle"] = {"payload_feedforward": True}
    assert payload["config"] == expected
    assert not control().vehicle.payload_feedforward  # the default


def test_the_spread_eyes_campaign_runs_the_eyes_campaigns_missions_with_its_markers_and_camera_only() -> None:
    """campaigns/eyes_spread.yaml differs from eyes.yaml in the markers' positions and the camera's field
    of view only, and its markers stay on the object: the top four on its top face, the side four on its
    lateral surface, each disk whole."""
    plain, spread = (yaml.safe_load((REPO / "campaigns" / n).read_text()) for n in ("eyes.yaml", "eyes_spread.yaml"))
    assert spread["grid"] == plain["grid"] and list(plain["config"]["parameters"]) == ["control"]
    parameters = spread["config"]["parameters"]
    assert set(parameters) == {"control", "object", "simulator"}
    assert parameters["control"] == plain["config"]["parameters"]["control"]
    assert parameters["simulator"] == {"sensors": {"camera": {"horizontal_fov": pytest.approx(np.radians(50.0))}}}
    assert list(parameters["object"]["object"]) == ["markers"]
    assert list(parameters["object"]["object"]["markers"]) == ["positions"]
    obj = object_model()
    positions = np.reshape(parameters["object"]["object"]["markers"]["positions"], (-1, 3))
    assert len(positions) == len(obj.markers.names)
    radius, half_length, disk = obj.radius, 0.5 * obj.length, obj.markers.radius
    for name, p in zip(obj.markers.names, positions, strict=True):
        if name.startswith("top"):
            assert p[2] == pytest.approx(half_length) and np.hypot(p[0], p[1]) + disk <= radius
        else:
            assert np.hypot(p[0], p[1]) == pytest.approx(radius, rel=1e-5)
            assert abs(p[2]) + disk <= half_length


def test_the_sharper_eyes_campaign_runs_the_spread_eyes_campaigns_missions_with_more_pixels_only() -> None:
    """campaigns/eyes_spread_1280x960.yaml is eyes_spread.yaml with the camera's 1280 x 960 pixels (the
    same field of view) and the free-space check's bag rate for its four times larger images."""
    spread, sharp = (
        yaml.safe_load((REPO / "campaigns" / n).read_text()) for n in ("eyes_spread.yaml", "eyes_spread_1280x960.yaml")
    )
    assert sharp["grid"] == spread["grid"] and "draws" not in spread and "draws" not in sharp
    expected = copy.deepcopy(spread["config"])
    camera = expected["parameters"]["simulator"]["sensors"]["camera"]
    default = simulator().sensors.camera
    assert (default.width, default.height) == (640, 480)
    camera |= {"width": 1280, "height": 960}
    image_rate = 1280 * 960 * 3 * default.rate / 1e6  # [MB per s of sim time]
    assert image_rate <= sharp["config"]["mission"]["bag_rate"] <= 1.1 * image_rate  # the images are most of it
    expected["mission"] = sharp["config"]["mission"]
    assert sharp["config"] == expected
