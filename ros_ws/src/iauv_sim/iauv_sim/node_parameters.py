"""Declaring a node's parameters from the nested defaults of a parameter file, and reading them back."""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from iauv_sim.parameters import flatten, unflatten


def declare_tree(node: Node, defaults: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Declare every leaf of `defaults` as a parameter `prefix.a.b` (its default the file's value) and
    return the nested tree of the values in force (defaults overridden by --params-file or -p)."""
    names = {}
    descriptor = ParameterDescriptor(dynamic_typing=True)
    for name, value in flatten(defaults).items():
        full = f"{prefix}{name}"
        node.declare_parameter(full, value, descriptor)
        names[name] = full
    return unflatten({name: node.get_parameter(full).value for name, full in names.items()})
