"""Configuration schemas (iauv_common.validation): strict types, ranges, unknown keys at every level
with the nearest known key, frozen values, one line per problem."""

from __future__ import annotations

import pytest
from iauv_common.validation import ConfigurationError, Schema, Vector3, field, validated
from pydantic import ValidationError


class Inner(Schema):
    gain: float = field("a gain", "1/s", gt=0.0)
    position: Vector3 = field("a point", "m")


class Outer(Schema):
    name: str = field("a name")
    count: int = field("a count", ge=1)
    enabled: bool = field("a switch")
    inner: Inner
    optional: Inner | None = None


GOOD = {"name": "a", "count": 2, "enabled": True, "inner": {"gain": 1, "position": [0.0, 0.0, 1.0]}}


def problems(values: dict) -> list[str]:
    with pytest.raises(ConfigurationError) as caught:
        validated(Outer, values, "parameters.test")
    return caught.value.problems


def test_valid_values_give_a_frozen_model_and_ints_pass_for_floats() -> None:
    model = validated(Outer, GOOD)
    assert model.inner.gain == 1.0
    with pytest.raises(ValidationError):
        model.count = 3  # type: ignore[misc]


def test_every_problem_is_one_line_naming_its_key_path() -> None:
    lines = problems({**GOOD, "count": "two", "enabled": "yes", "inner": {"gain": -1.0, "position": [0.0]}})
    assert len(lines) == 4
    assert "parameters.test.count: input should be a valid integer, got 'two'" in lines
    assert any(line.startswith("parameters.test.enabled: input should be a valid boolean") for line in lines)
    assert any(line.startswith("parameters.test.inner.gain: input should be greater than 0") for line in lines)
    assert any(line.startswith("parameters.test.inner.position: list should have at least 3 items") for line in lines)


def test_unknown_keys_at_any_level_name_the_nearest_known_key() -> None:
    assert problems({**GOOD, "cont": 1}) == ["parameters.test.cont: unknown key; did you mean count?"]
    nested = {**GOOD, "inner": {**GOOD["inner"], "gian": 2.0}}
    assert problems(nested) == ["parameters.test.inner.gian: unknown key; did you mean gain?"]
    optional = {**GOOD, "optional": {**GOOD["inner"], "xyz": 1}}
    assert problems(optional) == ["parameters.test.optional.xyz: unknown key; known: gain, position"]


def test_missing_keys_and_non_finite_numbers_are_refused() -> None:
    assert problems({k: v for k, v in GOOD.items() if k != "count"}) == ["parameters.test.count: missing"]
    lines = problems({**GOOD, "inner": {"gain": float("nan"), "position": [0.0, 0.0, 0.0]}})
    assert len(lines) == 1 and lines[0].startswith("parameters.test.inner.gain: input should be a finite number")
