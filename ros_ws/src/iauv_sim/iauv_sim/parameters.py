"""Reading the ROS 2 parameter YAML files of the simulator outside a node (tests, benchmarks, tools)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

PACKAGE_DIRECTORY = Path(__file__).resolve().parent


def config_directory() -> Path:
    """The package's config directory: the installed share/iauv_sim/config, or the source tree's."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

        try:
            return Path(get_package_share_directory("iauv_sim")) / "config"
        except PackageNotFoundError:
            pass
    except ImportError:
        pass
    return PACKAGE_DIRECTORY.parent / "config"


def load_parameter_file(path: str | Path) -> dict[str, Any]:
    """The `ros__parameters` mapping of a parameter file (first node entry, usually `/**`)."""
    with open(path) as handle:
        document = yaml.safe_load(handle)
    if not isinstance(document, dict) or not document:
        raise ValueError(f"{path}: not a ROS 2 parameter file")
    for entry in document.values():
        if isinstance(entry, dict) and "ros__parameters" in entry:
            return entry["ros__parameters"]
    raise ValueError(f"{path}: no ros__parameters section")


def load_config(name: str) -> dict[str, Any]:
    """Load config/<name>.yaml of this package."""
    return load_parameter_file(config_directory() / f"{name}.yaml")


def flatten(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mapping -> {'a.b.c': value}, the names ROS 2 gives nested parameters."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat


def unflatten(flat: dict[str, Any]) -> dict[str, Any]:
    """{'a.b.c': value} -> nested mapping."""
    tree: dict[str, Any] = {}
    for name, value in flat.items():
        node = tree
        *parents, leaf = name.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree
