"""Node parameters from the nested defaults of a package's parameter file, validated by its schema."""

from __future__ import annotations

import array
from typing import Any, TypeVar

from pydantic import BaseModel
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from iauv_common.parameter_files import flatten, unflatten
from iauv_common.validation import validated

Model = TypeVar("Model", bound=BaseModel)


def declare_parameters(node: Node, defaults: dict[str, Any]) -> dict[str, Any]:
    """Declare every leaf of the nested `defaults` as a parameter `a.b.c` (its default the file's
    value) and return the nested tree of the values in force (defaults overridden by --params-file or -p)."""
    descriptor = ParameterDescriptor(dynamic_typing=True)
    names = list(flatten(defaults).items())
    for name, value in names:
        node.declare_parameter(name, value, descriptor)
    return unflatten({name: _plain(node.get_parameter(name).value) for name, _ in names})


def _plain(value: Any) -> Any:
    """Array parameters as lists (rclpy gives arrays, tuples or lists)."""
    return list(value) if isinstance(value, array.array | tuple) else value


def node_config(node: Node, model: type[Model], defaults: dict[str, Any]) -> Model:
    """The node's parameters (declared from `defaults`) validated by `model`; raises
    iauv_common.validation.ConfigurationError with one line per problem."""
    return validated(model, declare_parameters(node, defaults))
