"""Configuration schemas: the base model every parameter schema derives from, and errors as one line
per problem naming the key path. Pure (pydantic v2).

Every parameter file and every `--config` override is checked against its schema before anything
starts (docs/parameters.md is generated from the same schemas): types are strict (a number where a
number is expected, `true`/`false` for switches, never a string), ranges are checked, and an unknown
key at any level is an error that names the nearest known key.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any, TypeVar, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError

Model = TypeVar("Model", bound=BaseModel)


class Schema(BaseModel):
    """A frozen, strict configuration block: no unknown keys, no type coercion (ints pass for floats),
    finite numbers only."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


Vector2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Vector3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Vector6 = Annotated[list[float], Field(min_length=6, max_length=6)]
Vector7 = Annotated[list[float], Field(min_length=7, max_length=7)]


def field(description: str, unit: str = "", **constraints: Any) -> Any:
    """A schema field: what it means, its unit (docs/parameters.md), and its range (ge, gt, le, lt,
    min_length, max_length). Schemas carry no defaults: the values live once, in the YAML files."""
    extra = {"unit": unit} if unit else None
    return Field(..., description=description, json_schema_extra=extra, **constraints)


class ConfigurationError(ValueError):
    """Configuration that does not fit its schema; `problems` holds one line per problem."""

    def __init__(self, problems: list[str]) -> None:
        super().__init__("\n".join(problems))
        self.problems = problems


def schema_in(annotation: Any) -> type[BaseModel] | None:
    """The schema a field's annotation holds, directly or as `Schema | None`."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in get_args(annotation):
        if isinstance(argument, type) and issubclass(argument, BaseModel):
            return argument
    return None


def _known_keys(model: type[BaseModel], path: tuple[Any, ...]) -> list[str]:
    """The keys a schema accepts at `path` (the parent of an unknown key)."""
    current: type[BaseModel] | None = model
    for part in path:
        if isinstance(part, int):
            continue
        if current is None or part not in current.model_fields:
            return []
        current = schema_in(current.model_fields[part].annotation)
    return sorted(current.model_fields) if current is not None else []


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def problems_of(error: ValidationError, model: type[BaseModel], prefix: str = "") -> list[str]:
    """One line per error: `key.path: what was expected, got what` (unknown keys get a suggestion)."""
    lines = []
    for item in error.errors(include_url=False):
        location = tuple(item["loc"])
        path = ".".join(str(p) for p in (prefix.split(".") if prefix else []) + list(location))
        if item["type"] == "extra_forbidden":
            known = _known_keys(model, location[:-1])
            close = difflib.get_close_matches(str(location[-1]), known, n=1)
            hint = f"; did you mean {close[0]}?" if close else (f"; known: {', '.join(known)}" if known else "")
            lines.append(f"{path}: unknown key{hint}")
        elif item["type"] == "missing":
            lines.append(f"{path}: missing")
        else:
            message = item["msg"][:1].lower() + item["msg"][1:]
            given = item.get("input")
            # a check across several keys names them itself: the whole mapping would say nothing more
            lines.append(f"{path}: {message}" + ("" if isinstance(given, dict) else f", got {_describe(given)}"))
    return lines


def validated(model: type[Model], values: dict[str, Any], prefix: str = "") -> Model:
    """`values` as an instance of `model`, or ConfigurationError with every problem (paths under `prefix`)."""
    try:
        return model.model_validate(values)
    except ValidationError as error:
        raise ConfigurationError(problems_of(error, model, prefix)) from None
